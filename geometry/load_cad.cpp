#include "geometry/load_cad.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <mutex>

#include "core/error.h"
#include "geometry/cad_reader.h"
#include "geometry/child_process.h"

namespace condor {
namespace {

// One reader process at a time: each is a copy of this process (child_process.h), and threads
// loading several CAD files at once would otherwise hold that many copies.
std::mutex& reader_mutex() {
  static std::mutex m;
  return m;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool is_step(std::string_view hint) {
  const std::string h = lower(std::string(hint));
  return h == "step" || h == "stp" || h == ".step" || h == ".stp";
}
bool is_iges(std::string_view hint) {
  const std::string h = lower(std::string(hint));
  return h == "iges" || h == "igs" || h == ".iges" || h == ".igs";
}

// The reader library's entry point: linked in (a static build), or opened once from the folder of
// the library this code is in (libcondor_geometry.so), where the build and the installation put
// libcondor_cad_reader.so beside it.
CadReadFunction cad_reader() {
#ifdef CONDOR_CAD_READER_LINKED
  return &condor_read_cad;
#else
  static const CadReadFunction f = [] {
    Dl_info self{};
    std::filesystem::path folder;
    if (dladdr(reinterpret_cast<void*>(&is_cad_file), &self) != 0 && self.dli_fname != nullptr)
      folder = std::filesystem::path(self.dli_fname).parent_path();
    const std::filesystem::path file = folder / CONDOR_CAD_READER_FILE;
    void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      throw InvalidInput("cannot load the STEP/IGES reader " + file.string() + " (" +
                         (why ? why : "unknown error") + ")");
    }
    void* symbol = dlsym(library, kCadReaderSymbol);
    if (symbol == nullptr)
      throw InvalidInput(file.string() + ": no " + kCadReaderSymbol + " in the STEP/IGES reader");
    return reinterpret_cast<CadReadFunction>(symbol);
  }();
  return f;
#endif
}

// One body per connected piece of each part the reader gives, welded.
std::vector<TriangleMesh> bodies_of(const std::vector<TriangleMesh>& parts,
                                    const std::string& label) {
  std::vector<TriangleMesh> bodies;
  for (const TriangleMesh& part : parts)
    for (auto& b : split_bodies(weld_vertices(part)))
      if (b.faces.rows() > 0) bodies.push_back(std::move(b));
  if (bodies.empty()) throw InvalidInput(label + ": the CAD file holds no faces");
  return bodies;
}

// Meshes as bytes, to carry them out of the child process that tessellated them.
std::string to_bytes(const std::vector<TriangleMesh>& bodies) {
  std::string out;
  auto put = [&out](const void* data, std::size_t size) {
    out.append(static_cast<const char*>(data), size);
  };
  const std::uint64_t count = bodies.size();
  put(&count, sizeof count);
  for (const TriangleMesh& b : bodies) {
    const std::uint64_t rows[2] = {std::uint64_t(b.vertices.rows()), std::uint64_t(b.faces.rows())};
    put(rows, sizeof rows);
    put(b.vertices.data(), sizeof(double) * std::size_t(b.vertices.size()));
    put(b.faces.data(), sizeof(int) * std::size_t(b.faces.size()));
  }
  return out;
}

std::vector<TriangleMesh> from_bytes(const std::string& bytes) {
  std::size_t at = 0;
  auto take = [&](void* data, std::size_t size) {
    CONDOR_CHECK(at + size <= bytes.size());
    std::memcpy(data, bytes.data() + at, size);
    at += size;
  };
  std::uint64_t count = 0;
  take(&count, sizeof count);
  std::vector<TriangleMesh> bodies(count);
  for (TriangleMesh& b : bodies) {
    std::uint64_t rows[2] = {0, 0};
    take(rows, sizeof rows);
    b.vertices.resize(Eigen::Index(rows[0]), 3);
    b.faces.resize(Eigen::Index(rows[1]), 3);
    take(b.vertices.data(), sizeof(double) * std::size_t(b.vertices.size()));
    take(b.faces.data(), sizeof(int) * std::size_t(b.faces.size()));
  }
  CONDOR_CHECK(at == bytes.size());
  return bodies;
}

// Read and tessellate in a child process (geometry/child_process.h), one file at a time: a
// damaged file that crashes OpenCASCADE gives an error instead of ending condor. The reader
// library is opened here, before the fork, so that the child never runs the dynamic loader.
std::vector<TriangleMesh> guarded(const CadReadRequest& request) {
  const std::lock_guard<std::mutex> lock(reader_mutex());
  const CadReadFunction read = cad_reader();
  const std::string label = request.label;
  const std::string bytes = run_in_child_process(
      [&] {
        std::vector<TriangleMesh> parts;
        read(&request, &parts);
        return to_bytes(bodies_of(parts, label));
      },
      label, "the CAD reader (OpenCASCADE)");
  return from_bytes(bytes);
}

}  // namespace

bool is_cad_file(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  return is_step(ext) || is_iges(ext);
}

std::vector<TriangleMesh> load_cad_bodies(const std::filesystem::path& file,
                                          const CadTessellation& tess) {
  const std::string label = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InvalidInput(label + ": no such file");
  if (std::filesystem::file_size(file, ec) == 0) throw InvalidInput(label + ": the file is empty");
  const std::string ext = file.extension().string();
  if (!is_step(ext) && !is_iges(ext))
    throw InvalidInput(label + ": not a STEP or IGES file (extension " + ext + ")");
  CadReadRequest request;
  request.label = label.c_str();
  request.file = file.c_str();
  request.step = is_step(ext);
  request.tess = tess;
  return guarded(request);
}

std::vector<TriangleMesh> load_cad_bodies_from_memory(std::string_view bytes,
                                                      std::string_view format_hint,
                                                      const std::string& label,
                                                      const CadTessellation& tess) {
  if (bytes.empty()) throw InvalidInput(label + ": the file is empty");
  if (!is_step(format_hint))
    throw InvalidInput(label + ": only STEP is read from memory (format " +
                       std::string(format_hint) + ")");
  CadReadRequest request;
  request.label = label.c_str();
  request.bytes = bytes.data();
  request.size = bytes.size();
  request.step = true;
  request.tess = tess;
  return guarded(request);
}

}  // namespace condor
