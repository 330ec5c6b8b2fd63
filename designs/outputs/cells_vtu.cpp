#include "designs/outputs/cells_vtu.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <sstream>
#include <string_view>
#include <vector>
#include <zlib.h>

#include "core/error.h"
#include "geometry/atomic_file.h"

namespace condor {
namespace {

constexpr char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr std::uint8_t kVtkLine = 3;

void base64_append(std::string& out, const std::uint8_t* data, std::size_t n) {
  out.reserve(out.size() + 4 * ((n + 2) / 3));
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (std::uint32_t(data[i + 1]) << 8) |
                            std::uint32_t(data[i + 2]);
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += kB64[v & 63];
  }
  if (i < n) {
    std::uint32_t v = std::uint32_t(data[i]) << 16;
    if (i + 1 < n) v |= std::uint32_t(data[i + 1]) << 8;
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += i + 1 < n ? kB64[(v >> 6) & 63] : '=';
    out += '=';
  }
}

// Where the writer's text goes: a stream, appended to piece by piece, so that a large lattice's
// file is never held whole in memory.
struct VtuOut {
  std::ostream& os;
  VtuOut& operator+=(std::string_view text) {
    os.write(text.data(), std::streamsize(text.size()));
    return *this;
  }
  VtuOut& operator+=(char c) {
    os.put(c);
    return *this;
  }
};

// The base64 of n bytes to `out`, in pieces of a multiple of 3 bytes, so that the text is that of
// the whole and no more than a piece's text is held.
void base64_to(VtuOut& out, const std::uint8_t* data, std::size_t n) {
  constexpr std::size_t kPiece = 3 * 16384;
  std::string text;
  for (std::size_t at = 0; at < n; at += kPiece) {
    text.clear();
    base64_append(text, data + at, std::min(kPiece, n - at));
    out += text;
  }
}

// VTK's zlib block size (vtkDataCompressor default): each block compresses on its own.
constexpr std::size_t kBlockBytes = 32768;

template <class T>
const char* vtk_type_of();
template <>
const char* vtk_type_of<double>() {
  return "Float64";
}
template <>
const char* vtk_type_of<std::int64_t>() {
  return "Int64";
}
template <>
const char* vtk_type_of<std::uint64_t>() {
  return "UInt64";
}
template <>
const char* vtk_type_of<std::uint8_t>() {
  return "UInt8";
}

void append_u64(std::vector<std::uint8_t>& buf, std::uint64_t v) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
  buf.insert(buf.end(), b, b + sizeof v);
}

// The base64 of one array's bytes. Raw: a UInt64 byte count, then the values, as one stream.
// Compressed (VTK's layout): the header [#blocks, block size, size of a partial last block (0:
// full), compressed size of each block] as one base64 stream, the zlib blocks as another.
// `fill(first, dst, n)` writes bytes [first, first + n) of the array to dst; it is called for
// each zlib block in order, so that the whole array is never made when it is compressed.
using FillBytes = std::function<void(std::size_t first, std::uint8_t* dst, std::size_t n)>;

void encode_to(VtuOut& out, std::size_t bytes, const FillBytes& fill, bool compress) {
  std::vector<std::uint8_t> head;
  if (!compress) {
    append_u64(head, bytes);
    head.resize(head.size() + bytes);
    if (bytes > 0) fill(0, head.data() + sizeof(std::uint64_t), bytes);
    base64_to(out, head.data(), head.size());
    return;
  }
  const std::size_t blocks = (bytes + kBlockBytes - 1) / kBlockBytes;
  std::vector<std::uint8_t> body;
  std::vector<std::uint64_t> sizes;
  std::vector<std::uint8_t> block(kBlockBytes);
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(kBlockBytes, bytes - b * kBlockBytes);
    fill(b * kBlockBytes, block.data(), n);
    uLongf size = compressBound(uLong(n));
    const std::size_t at = body.size();
    body.resize(at + size);
    // Level 1: doubles of a relaxed lattice compress little better at higher levels, and the
    // file of a large run should not cost seconds.
    CONDOR_CHECK(compress2(body.data() + at, &size, block.data(), uLong(n), 1) == Z_OK);
    body.resize(at + size);
    sizes.push_back(size);
  }
  append_u64(head, blocks);
  append_u64(head, kBlockBytes);
  append_u64(head, bytes % kBlockBytes);
  for (std::uint64_t z : sizes) append_u64(head, z);
  base64_to(out, head.data(), head.size());
  base64_to(out, body.data(), body.size());
}

// The opening of a DataArray element, up to its data.
template <class T>
void data_array_head(VtuOut& out, const char* name, int components, std::size_t count,
                     bool with_tuples) {
  out += "        <DataArray type=\"";
  out += vtk_type_of<T>();
  out += '"';
  if (name) {
    out += " Name=\"";
    out += name;
    out += '"';
  }
  // FieldData arrays belong to no point or cell: VTK needs their length given.
  if (with_tuples) out += " NumberOfTuples=\"" + std::to_string(count) + '"';
  out +=
      " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"binary\">\n          ";
}

// One DataArray of `count` values, value i being value_at(i), made a zlib block at a time.
template <class T, class ValueAt>
void data_array_of(VtuOut& out, const char* name, int components, std::size_t count,
                   ValueAt&& value_at, bool compress) {
  static_assert(kBlockBytes % sizeof(T) == 0);
  data_array_head<T>(out, name, components, count, false);
  encode_to(
      out, count * sizeof(T),
      [&](std::size_t first, std::uint8_t* dst, std::size_t n) {
        const std::size_t i0 = first / sizeof(T), m = n / sizeof(T);
        for (std::size_t i = 0; i < m; ++i) {
          const T v = value_at(i0 + i);
          std::memcpy(dst + i * sizeof(T), &v, sizeof(T));
        }
      },
      compress);
  out += "\n        </DataArray>\n";
}

// One DataArray of `values`.
template <class T>
void data_array(VtuOut& out, const char* name, int components, const std::vector<T>& values,
                bool compress, bool with_tuples = false) {
  data_array_head<T>(out, name, components, values.size(), with_tuples);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
  encode_to(
      out, values.size() * sizeof(T),
      [&](std::size_t first, std::uint8_t* dst, std::size_t n) {
        std::memcpy(dst, bytes + first, n);
      },
      compress);
  out += "\n        </DataArray>\n";
}

int b64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decode base64, tolerating whitespace and several concatenated padded blocks (VTK writes the
// header and the data as separate blocks in some modes).
bool base64_decode(std::string_view s, std::vector<std::uint8_t>& out) {
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') {
      acc = 0;
      bits = 0;  // end of a block
      continue;
    }
    const int v = b64_value(c);
    if (v < 0) return false;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t((acc >> bits) & 0xFF));
    }
  }
  return true;
}

struct XmlElement {
  std::string_view attributes;  // text between the tag name and '>'
  std::string_view body;        // text between '>' and the closing tag
};

std::string attribute(std::string_view attrs, std::string_view name) {
  std::size_t pos = 0;
  while ((pos = attrs.find(name, pos)) != std::string_view::npos) {
    const bool starts = pos == 0 || attrs[pos - 1] == ' ' || attrs[pos - 1] == '\n' ||
                        attrs[pos - 1] == '\t' || attrs[pos - 1] == '\r';
    const std::size_t eq = pos + name.size();
    if (starts && eq + 1 < attrs.size() && attrs[eq] == '=' &&
        (attrs[eq + 1] == '"' || attrs[eq + 1] == '\'')) {
      const char q = attrs[eq + 1];
      const std::size_t end = attrs.find(q, eq + 2);
      if (end == std::string_view::npos) return {};
      return std::string(attrs.substr(eq + 2, end - eq - 2));
    }
    pos = eq;
  }
  return {};
}

// All <DataArray ...>...</DataArray> elements inside `scope`.
std::vector<XmlElement> data_arrays(std::string_view scope) {
  std::vector<XmlElement> out;
  std::size_t pos = 0;
  while ((pos = scope.find("<DataArray", pos)) != std::string_view::npos) {
    const std::size_t gt = scope.find('>', pos);
    if (gt == std::string_view::npos) break;
    XmlElement e;
    e.attributes = scope.substr(pos + 10, gt - pos - 10);
    if (gt > 0 && scope[gt - 1] == '/') {
      pos = gt + 1;
      out.push_back(e);
      continue;
    }
    const std::size_t end = scope.find("</DataArray>", gt);
    if (end == std::string_view::npos) break;
    e.body = scope.substr(gt + 1, end - gt - 1);
    out.push_back(e);
    pos = end + 12;
  }
  return out;
}

std::string_view section(std::string_view text, std::string_view tag) {
  std::string open = "<", close = "</";
  open += tag;
  close += tag;
  close += '>';
  const std::size_t a = text.find(open);
  if (a == std::string_view::npos) return {};
  const std::size_t gt = text.find('>', a);
  const std::size_t b = text.find(close, gt);
  if (gt == std::string_view::npos || b == std::string_view::npos) return {};
  return text.substr(gt + 1, b - gt - 1);
}

// How the file's binary arrays are laid out (the <VTKFile> attributes).
struct Layout {
  std::string label;
  std::size_t header_bytes = 4;  // UInt32 (VTK's default) or UInt64
  bool compressed = false;       // vtkZLibDataCompressor
};

std::uint64_t header_item(const std::vector<std::uint8_t>& bytes, std::size_t i, std::size_t size) {
  if (size == 4) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + 4 * i, 4);
    return v;
  }
  std::uint64_t v;
  std::memcpy(&v, bytes.data() + 8 * i, 8);
  return v;
}

// The value bytes of an inline binary array: after its byte count, or inflated from its blocks.
std::vector<std::uint8_t> binary_values(const XmlElement& e, const Layout& f,
                                        const std::string& what) {
  std::vector<std::uint8_t> bytes;
  if (!base64_decode(e.body, bytes))
    throw InvalidInput(f.label + ": " + what + ": bad base64 data");
  const std::size_t h = f.header_bytes;
  auto truncated = [&] { return InvalidInput(f.label + ": " + what + ": truncated data"); };
  if (!f.compressed) {
    if (bytes.size() < h) throw truncated();
    return std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(h), bytes.end());
  }
  if (bytes.size() < 3 * h) throw truncated();
  const std::uint64_t blocks = header_item(bytes, 0, h);
  const std::uint64_t block = header_item(bytes, 1, h);
  const std::uint64_t last = header_item(bytes, 2, h);
  if (blocks > bytes.size() || (blocks > 0 && (block == 0 || block > (std::uint64_t(1) << 30))))
    throw InvalidInput(f.label + ": " + what + ": bad compression header");
  if (bytes.size() < (3 + blocks) * h) throw truncated();
  std::vector<std::uint8_t> out;
  std::size_t at = (3 + blocks) * h;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t size = header_item(bytes, 3 + b, h);
    const std::uint64_t want = (b + 1 == blocks && last != 0) ? last : block;
    if (size > bytes.size() - at) throw truncated();
    const std::size_t start = out.size();
    out.resize(start + want);
    uLongf got = uLongf(want);
    if (uncompress(out.data() + start, &got, bytes.data() + at, uLong(size)) != Z_OK || got != want)
      throw InvalidInput(f.label + ": " + what + ": bad zlib data");
    at += size;
  }
  return out;
}

// Values of a Float64 (or Float32) array as doubles; expects at least count values.
std::vector<double> read_doubles(const XmlElement& e, std::size_t count, const Layout& f,
                                 const std::string& what) {
  const std::string& label = f.label;
  const std::string type = attribute(e.attributes, "type");
  const std::string format = attribute(e.attributes, "format");
  std::vector<double> out;
  out.reserve(count);
  if (format == "ascii") {
    const char* p = e.body.data();
    const char* end = p + e.body.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
      if (p >= end) break;
      double v = 0.0;
      auto [q, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) throw InvalidInput(label + ": " + what + ": bad ascii number");
      out.push_back(v);
      p = q;
    }
  } else if (format == "binary") {
    const std::size_t item = type == "Float32" ? 4 : type == "Float64" ? 8 : 0;
    if (item == 0)
      throw InvalidInput(label + ": " + what + ": type " + type + " (expected Float64 or Float32)");
    const std::vector<std::uint8_t> bytes = binary_values(e, f, what);
    const std::size_t n = bytes.size() / item;
    for (std::size_t i = 0; i < n; ++i) {
      if (item == 8) {
        double v;
        std::memcpy(&v, bytes.data() + 8 * i, 8);
        out.push_back(v);
      } else {
        float v;
        std::memcpy(&v, bytes.data() + 4 * i, 4);
        out.push_back(double(v));
      }
    }
  } else {
    throw InvalidInput(label + ": " + what + ": format \"" + format +
                       "\" is not supported (use ascii or inline binary)");
  }
  if (out.size() < count) {
    throw InvalidInput(label + ": " + what + " has " + std::to_string(out.size()) +
                       " values, expected " + std::to_string(count));
  }
  out.resize(count);
  return out;
}

// A UInt8 text field (ascii or binary).
std::string read_text(const XmlElement& e, const Layout& f, const std::string& what) {
  const std::string format = attribute(e.attributes, "format");
  std::string out;
  if (format == "binary") {
    const std::vector<std::uint8_t> bytes = binary_values(e, f, what);
    out.assign(bytes.begin(), bytes.end());
  } else {
    const char* p = e.body.data();
    const char* end = p + e.body.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
      if (p >= end) break;
      unsigned v = 0;
      auto [q, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || v > 255) throw InvalidInput(f.label + ": " + what + ": bad text");
      out += char(v);
      p = q;
    }
  }
  return out;
}

Points to_points(const std::vector<double>& v, std::size_t n) {
  Points p(Eigen::Index(n), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(Eigen::Index(i), a) = v[3 * i + std::size_t(a)];
  return p;
}

}  // namespace

VtuField VtuField::of_text(std::string name, std::string text) {
  VtuField f;
  f.name = std::move(name);
  f.kind = Kind::kText;
  f.text = std::move(text);
  return f;
}

VtuField VtuField::of_number(std::string name, double value) {
  VtuField f;
  f.name = std::move(name);
  f.kind = Kind::kFloat64;
  f.number = value;
  return f;
}

VtuField VtuField::of_count(std::string name, std::uint64_t value) {
  VtuField f;
  f.name = std::move(name);
  f.kind = Kind::kUInt64;
  f.count = value;
  return f;
}

void write_cells_vtu_to(std::ostream& stream, const Model& model, const State& state,
                        const Eigen::VectorXd& cell_tension, const Eigen::VectorXd& spring_tension,
                        const std::vector<VtuField>& fields, const CellsVtuFormat& format) {
  const Lattice& L = model.lattice;
  const std::size_t nc = L.cells(), ns = L.springs();
  CONDOR_CHECK(std::size_t(state.positions.rows()) == nc);
  CONDOR_CHECK(std::size_t(state.orientations.rows()) == nc);
  CONDOR_CHECK(std::size_t(cell_tension.size()) == nc);
  CONDOR_CHECK(std::size_t(spring_tension.size()) == ns);
  CONDOR_CHECK(format.um_per_unit > 0.0 && std::isfinite(format.um_per_unit));
  const bool z = format.compress;
  const double unit = format.um_per_unit;

  VtuOut out{stream};
  out += "<?xml version=\"1.0\"?>\n";
  out += "<!-- condor cells.vtu: points = cells (" + format.length_unit +
         "), lines = springs; see docs/outputs.md -->\n";
  out +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\"";
  if (z) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n  <UnstructuredGrid>\n    <FieldData>\n";
  std::vector<VtuField> all = {VtuField::of_text("length_unit", format.length_unit),
                               VtuField::of_number("um_per_length_unit", unit),
                               VtuField::of_text("tension_unit", "kappa_NN um")};
  all.insert(all.end(), fields.begin(), fields.end());
  for (const VtuField& f : all) {
    switch (f.kind) {
      case VtuField::Kind::kText:
        data_array(out, f.name.c_str(), 1, std::vector<std::uint8_t>(f.text.begin(), f.text.end()),
                   z, true);
        break;
      case VtuField::Kind::kFloat64:
        data_array(out, f.name.c_str(), 1, std::vector<double>{f.number}, z, true);
        break;
      case VtuField::Kind::kUInt64:
        data_array(out, f.name.c_str(), 1, std::vector<std::uint64_t>{f.count}, z, true);
        break;
    }
  }
  out += "    </FieldData>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(nc) + "\" NumberOfCells=\"" +
         std::to_string(ns) + "\">\n";
  out += "      <Points>\n";
  // Lengths divided by the unit (a division by 1 leaves a value as it is).
  const double* pos = state.positions.data();
  const double* ref = L.reference_positions.data();
  data_array_of<double>(
      out, nullptr, 3, 3 * nc, [&](std::size_t i) { return pos[i] / unit; }, z);
  out += "      </Points>\n";

  // The arrays that are not the model's own are made a zlib block at a time: for a million cells
  // one such array is ~100 MB, and the writer runs beside the figures and the tissue mesh.
  out += "      <Cells>\n";
  data_array_of<std::int64_t>(
      out, "connectivity", 1, 2 * ns,
      [&](std::size_t i) {
        return std::int64_t(i % 2 == 0 ? L.spring_i[i / 2] : L.spring_j[i / 2]);
      },
      z);
  data_array_of<std::int64_t>(
      out, "offsets", 1, ns, [](std::size_t s) { return std::int64_t(2 * (s + 1)); }, z);
  data_array_of<std::uint8_t>(
      out, "types", 1, ns, [](std::size_t) { return kVtkLine; }, z);
  out += "      </Cells>\n";

  out += "      <PointData Scalars=\"tension\" Vectors=\"displacement\">\n";
  const double* orient = state.orientations.data();
  data_array_of<double>(
      out, "orientation", 3, 3 * nc, [&](std::size_t i) { return orient[i]; }, z);
  data_array_of<double>(
      out, "reference_position", 3, 3 * nc, [&](std::size_t i) { return ref[i] / unit; }, z);
  data_array_of<double>(
      out, "displacement", 3, 3 * nc, [&](std::size_t i) { return (pos[i] - ref[i]) / unit; }, z);
  data_array_of<double>(
      out, "tension", 1, nc, [&](std::size_t c) { return cell_tension[Eigen::Index(c)]; }, z);
  data_array(out, "fixed", 1, L.fixed, z);
  if (state.polarisations.size() > 0) {  // the polarisation option: p per cell
    CONDOR_CHECK(std::size_t(state.polarisations.size()) == nc);
    data_array_of<double>(
        out, "polarisation", 1, nc,
        [&](std::size_t c) { return state.polarisations[Eigen::Index(c)]; }, z);
  }
  data_array_of<std::uint8_t>(
      out, "outside", 1, nc,
      [&](std::size_t c) {
        return std::uint8_t(
            model.working_area.inside(state.positions.row(Eigen::Index(c)).transpose()) ? 0 : 1);
      },
      z);
  out += "      </PointData>\n";

  out += "      <CellData Scalars=\"spring_tension\">\n";
  data_array_of<double>(
      out, "stiffness", 1, ns, [&](std::size_t s) { return L.stiffness(L.kind[s]) / L.kappa_nn; },
      z);
  data_array_of<double>(
      out, "rest_length", 1, ns, [&](std::size_t s) { return L.rest_length(L.kind[s]) / unit; }, z);
  data_array(out, "delta", 1, L.delta, z);
  data_array_of<double>(
      out, "spring_tension", 1, ns, [&](std::size_t s) { return spring_tension[Eigen::Index(s)]; },
      z);
  out += "      </CellData>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

std::string cells_vtu_text(const Model& model, const State& state,
                           const Eigen::VectorXd& cell_tension,
                           const Eigen::VectorXd& spring_tension,
                           const std::vector<VtuField>& fields, const CellsVtuFormat& format) {
  std::ostringstream out;
  write_cells_vtu_to(out, model, state, cell_tension, spring_tension, fields, format);
  return std::move(out).str();
}

void write_cells_vtu(const std::filesystem::path& file, const Model& model, const State& state,
                     const Eigen::VectorXd& cell_tension, const Eigen::VectorXd& spring_tension,
                     const CellsVtuFormat& format) {
  write_file_atomically(file, [&](std::ostream& out) {
    write_cells_vtu_to(out, model, state, cell_tension, spring_tension, {}, format);
  });
}

CellsVtuState parse_cells_vtu(std::string_view text, const std::string& label) {
  const std::size_t vtk = text.find("<VTKFile");
  if (vtk == std::string_view::npos)
    throw InvalidInput(label + ": not a VTK XML file (no <VTKFile>)");
  const std::string_view vtk_attrs = text.substr(vtk, text.find('>', vtk) - vtk);
  if (attribute(vtk_attrs, "type") != "UnstructuredGrid")
    throw InvalidInput(label + ": not a VTK UnstructuredGrid file");
  Layout layout;
  layout.label = label;
  const std::string compressor = attribute(vtk_attrs, "compressor");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    throw InvalidInput(label + ": compressor " + compressor +
                       " is not supported (save with zlib or uncompressed)");
  layout.compressed = !compressor.empty();
  const std::string bo = attribute(vtk_attrs, "byte_order");
  if (!bo.empty() && bo != "LittleEndian")
    throw InvalidInput(label + ": byte_order " + bo + " is not supported");
  const std::string header_type = attribute(vtk_attrs, "header_type");
  if (!header_type.empty() && header_type != "UInt32" && header_type != "UInt64")
    throw InvalidInput(label + ": header_type " + header_type + " is not supported");
  layout.header_bytes = header_type == "UInt64" ? 8 : 4;  // UInt32: VTK's default

  const std::size_t piece = text.find("<Piece");
  if (piece == std::string_view::npos) throw InvalidInput(label + ": no <Piece>");
  const std::string_view piece_attrs = text.substr(piece, text.find('>', piece) - piece);
  const std::string np = attribute(piece_attrs, "NumberOfPoints");
  std::size_t n = 0;
  {
    auto [p, ec] = std::from_chars(np.data(), np.data() + np.size(), n);
    if (ec != std::errc() || p != np.data() + np.size() || n == 0 || n > (std::size_t(1) << 31))
      throw InvalidInput(label + ": NumberOfPoints = \"" + np + "\" is not a valid cell count");
  }

  CellsVtuState st;
  // Files without units (older condor, or saved by ParaView without field data) are in µm.
  for (const XmlElement& e : data_arrays(section(text.substr(0, piece), "FieldData"))) {
    const std::string name = attribute(e.attributes, "Name");
    if (name == "um_per_length_unit") {
      st.um_per_unit = read_doubles(e, 1, layout, "FieldData um_per_length_unit")[0];
      if (!(st.um_per_unit > 0.0) || !std::isfinite(st.um_per_unit))
        throw InvalidInput(label + ": FieldData um_per_length_unit must be a positive number");
    } else if (name == "length_unit") {
      st.length_unit = read_text(e, layout, "FieldData length_unit");
    }
  }

  const auto points = data_arrays(section(text, "Points"));
  if (points.empty()) throw InvalidInput(label + ": no <Points> array");
  const auto point_data = data_arrays(section(text, "PointData"));
  auto find = [&](const char* name) -> const XmlElement& {
    for (const auto& e : point_data)
      if (attribute(e.attributes, "Name") == name) return e;
    throw InvalidInput(label + ": no point data array '" + std::string(name) +
                       "' (is this a condor cells.vtu?)");
  };

  const double u = st.um_per_unit;
  st.positions = to_points(read_doubles(points[0], 3 * n, layout, "Points"), n) * u;
  st.orientations = to_points(read_doubles(find("orientation"), 3 * n, layout, "orientation"), n);
  st.reference_positions =
      to_points(read_doubles(find("reference_position"), 3 * n, layout, "reference_position"), n) *
      u;
  for (const auto& e : point_data) {
    if (attribute(e.attributes, "Name") != "polarisation") continue;
    const std::vector<double> p = read_doubles(e, n, layout, "polarisation");
    st.polarisations = Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size()));
  }
  return st;
}

CellsVtuState read_cells_vtu(const std::filesystem::path& file) {
  return parse_cells_vtu(read_file(file), file.string());
}

State resume_state_from_vtu(const Model& model, const CellsVtuState& vtu,
                            const std::string& label) {
  const Lattice& L = model.lattice;
  if (std::size_t(vtu.positions.rows()) != L.cells()) {
    throw InvalidInput(label + ": holds " + std::to_string(vtu.positions.rows()) +
                       " cells, but this design's lattice has " + std::to_string(L.cells()) +
                       " (was it written with another design or --l0?)");
  }
  const double tol = 1e-6 * L.l0;
  for (Eigen::Index c = 0; c < vtu.positions.rows(); ++c) {
    if (!((vtu.reference_positions.row(c) - L.reference_positions.row(c)).cwiseAbs().maxCoeff() <=
          tol)) {
      std::ostringstream os;
      os << label << ": reference_position of cell " << c
         << " does not match this design's lattice (was it written with another design or --l0?)";
      throw InvalidInput(os.str());
    }
  }
  State s;
  s.positions = vtu.positions;
  s.orientations = vtu.orientations;
  for (Eigen::Index c = 0; c < s.orientations.rows(); ++c) {
    const double len = s.orientations.row(c).norm();
    if (!(len > 0.0) || !std::isfinite(len) || !s.positions.row(c).allFinite()) {
      std::ostringstream os;
      os << label << ": cell " << c << " has a non-finite position or a zero orientation";
      throw InvalidInput(os.str());
    }
    s.orientations.row(c) /= len;
  }
  // The polarisations, with that option: the file's, or polarised cells if it has none.
  if (model.polarisation.enabled && vtu.polarisations.size() == vtu.positions.rows()) {
    s.polarisations = vtu.polarisations;
    for (Eigen::Index c = 0; c < s.polarisations.size(); ++c) {
      if (!(s.polarisations[c] >= 0.0 && s.polarisations[c] <= 1.0)) {
        throw InvalidInput(label + ": cell " + std::to_string(c) +
                           " has a polarisation outside [0, 1]");
      }
    }
  }
  start_polarisations(model, s);
  return s;
}

}  // namespace condor
