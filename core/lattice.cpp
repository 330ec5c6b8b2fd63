#include "core/lattice.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.h"

namespace condor {
namespace {

constexpr double kSqrt2 = std::numbers::sqrt2;

// Nearest-neighbour offsets (±1, ±1, 0) and permutations, then next-nearest (±2, 0, 0) and
// permutations: of each ± pair only the one that is positive in (k, j, i) order, the order cells
// are numbered in, so that each spring is created once, from its lower-numbered end.
struct Offset {
  int di, dj, dk;
  SpringKind kind;
};

constexpr std::array<Offset, 9> kPositiveOffsets = {{
    {1, 1, 0, SpringKind::nearest},
    {-1, 1, 0, SpringKind::nearest},
    {1, 0, 1, SpringKind::nearest},
    {-1, 0, 1, SpringKind::nearest},
    {0, 1, 1, SpringKind::nearest},
    {0, -1, 1, SpringKind::nearest},
    {2, 0, 0, SpringKind::next_nearest},
    {0, 2, 0, SpringKind::next_nearest},
    {0, 0, 2, SpringKind::next_nearest},
}};

std::string fmt_double(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void require_positive(double v, const char* name, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InvalidInput(std::string(name) + " = " + fmt_double(v) + unit +
                       ": must be a positive finite number");
  }
}

void require_delta(double d, const std::string& name) {
  if (!(d >= 0.0 && d < 1.0)) {
    throw InvalidInput(name + " = " + fmt_double(d) + ": must be in [0, 1)");
  }
}

// Bytes of memory the OS says a new allocation may use (MemAvailable), or 0 if unknown.
std::size_t available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

}  // namespace

double Lattice::rest_length(SpringKind k) const {
  return k == SpringKind::nearest ? l0 : kSqrt2 * l0;
}

double Lattice::cube_edge() const {
  return kSqrt2 * l0;
}

double Lattice::volume_per_site() const {
  const double a = cube_edge();
  return a * a * a / 4.0;
}

std::size_t Lattice::bytes() const {
  auto vbytes = [](const auto& v) { return v.size() * sizeof(v[0]); };
  return static_cast<std::size_t>(reference_positions.size()) * sizeof(double) + vbytes(fixed) +
         vbytes(colour) + vbytes(spring_i) + vbytes(spring_j) + vbytes(kind) + vbytes(delta) +
         vbytes(neighbour_count) + vbytes(neighbour) + vbytes(neighbour_spring);
}

std::size_t estimated_bytes_per_cell() {
  // Lattice: reference position 24, flags 2, 9 springs * 21, neighbour table 1 + 18 * 8.
  // Solver state: positions and orientations 48, gradient 48, relaxer velocity 48, best state 48;
  // the kernels' slot table (core/slot_table.h) 20 slots * 5 (uniform Delta).
  return 24 + 2 + 9 * 21 + 1 + 18 * 8 + 4 * 48 + 20 * 5;
}

int fcc_colour(const std::array<std::int32_t, 3>& site) {
  // Parity class (which of the 4 simple-cubic sublattices of FCC), then the parity of half the
  // coordinate sum of the even remainder: together the coset of site in 2 * FCC.
  const int pi = site[0] & 1, pj = site[1] & 1, pk = site[2] & 1;
  const int parity_class = pi ? (pj ? 1 : 2) : (pj ? 3 : 0);  // (1,1,0)->1, (1,0,1)->2, (0,1,1)->3
  const std::int64_t even_sum =
      static_cast<std::int64_t>(site[0] - pi) + (site[1] - pj) + (site[2] - pk);
  const int half_parity = static_cast<int>(((even_sum / 2) % 2 + 2) % 2);
  return parity_class * 2 + half_parity;
}

Lattice build_fcc_lattice(const Region& region, const LatticeParams& params) {
  require_positive(params.l0, "l0", " µm");
  require_positive(params.kappa_nn, "kappa_nn", "");
  require_positive(params.kappa_ratio, "kappa_ratio", "");
  require_delta(params.delta, "delta");

  const Aabb box = region.bounds();
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(box.lo[a]) || !std::isfinite(box.hi[a]) || !(box.hi[a] >= box.lo[a])) {
      throw InvalidInput("region bounds are not a finite box (axis " + std::to_string(a) + ": " +
                         fmt_double(box.lo[a]) + " .. " + fmt_double(box.hi[a]) + " µm)");
    }
  }

  const double h = params.l0 / kSqrt2;  // half the cubic lattice constant
  const Vec3 centre = box.centre();
  std::array<std::int64_t, 3> n{};
  double box_sites = 1.0;
  for (int a = 0; a < 3; ++a) {
    n[a] = static_cast<std::int64_t>(std::ceil(0.5 * box.extent()[a] / h));
    box_sites *= static_cast<double>(2 * n[a] + 1);
  }
  // Scanning the box costs one inside test per site; refuse boxes no machine could scan.
  constexpr double kMaxScannedSites = 4.0e10;
  if (box_sites / 2.0 > kMaxScannedSites || n[0] > (1 << 29) || n[1] > (1 << 29) ||
      n[2] > (1 << 29)) {
    throw InvalidInput("region bounds " + fmt_double(box.extent().maxCoeff()) +
                       " µm across hold about " + fmt_double(box_sites / 2.0) +
                       " lattice sites at l0 = " + fmt_double(params.l0) +
                       " µm: far more than any machine can hold (check the units)");
  }

  // Scan slabs of constant k in parallel; concatenating them in k order keeps cells sorted by
  // (k, j, i), which makes the site -> cell lookup a binary search.
  const std::int64_t nk = 2 * n[2] + 1;
  std::vector<std::vector<std::array<std::int32_t, 3>>> slabs(static_cast<std::size_t>(nk));
  tbb::parallel_for(std::int64_t{0}, nk, [&](std::int64_t kk) {
    const auto k = static_cast<std::int32_t>(kk - n[2]);
    auto& slab = slabs[static_cast<std::size_t>(kk)];
    for (std::int64_t j = -n[1]; j <= n[1]; ++j) {
      for (std::int64_t i = -n[0]; i <= n[0]; ++i) {
        if (((i + j + k) & 1) != 0) continue;
        const Vec3 p = centre + h * Vec3(double(i), double(j), double(k));
        if (region.in_working_area(p)) slab.push_back({std::int32_t(i), std::int32_t(j), k});
      }
    }
  });
  std::size_t count = 0;
  for (const auto& s : slabs) count += s.size();
  if (count == 0) {
    throw InvalidInput("the working area holds no lattice site at l0 = " + fmt_double(params.l0) +
                       " µm (is it smaller than one lattice spacing?)");
  }
  std::size_t limit = params.max_cells;
  if (limit == 0) {
    const std::size_t avail = available_memory_bytes();
    limit = avail > 0
                ? static_cast<std::size_t>(0.8 * double(avail) / double(estimated_bytes_per_cell()))
                : std::size_t(1) << 31;
  }
  limit = std::min<std::size_t>(limit, std::size_t(1) << 30);
  if (count > limit) {
    throw InvalidInput("the working area holds " + std::to_string(count) +
                       " cells at l0 = " + fmt_double(params.l0) + " µm, more than the limit of " +
                       std::to_string(limit) + " cells (memory or max_cells): increase l0");
  }

  std::vector<std::array<std::int32_t, 3>> sites;
  sites.reserve(count);
  for (auto& s : slabs) {
    sites.insert(sites.end(), s.begin(), s.end());
    std::vector<std::array<std::int32_t, 3>>().swap(s);
  }
  Lattice L = fcc_lattice_on_sites(sites, centre, params);
  tbb::parallel_for(Index{0}, Index(L.cells()), [&](Index c) {
    L.fixed[std::size_t(c)] = region.in_tether(L.reference_positions.row(c).transpose()) ? 1 : 0;
  });
  return L;
}

Lattice fcc_lattice_on_sites(const std::vector<std::array<std::int32_t, 3>>& sites,
                             const Vec3& centre, const LatticeParams& params) {
  require_positive(params.l0, "l0", " µm");
  require_positive(params.kappa_nn, "kappa_nn", "");
  require_positive(params.kappa_ratio, "kappa_ratio", "");
  require_delta(params.delta, "delta");
  const double h = params.l0 / kSqrt2;
  const std::size_t count = sites.size();
  Lattice L;
  L.l0 = params.l0;
  L.kappa_nn = params.kappa_nn;
  L.kappa_ratio = params.kappa_ratio;
  const auto N = static_cast<Index>(count);
  L.reference_positions.resize(N, 3);
  L.fixed.assign(count, 0);
  L.colour.resize(count);
  tbb::parallel_for(Index{0}, N, [&](Index c) {
    const auto& s = sites[std::size_t(c)];
    CONDOR_CHECK_MSG(((s[0] + s[1] + s[2]) & 1) == 0, "site " << c << " is not an FCC site");
    const Vec3 p = centre + h * Vec3(double(s[0]), double(s[1]), double(s[2]));
    L.reference_positions.row(c) = p.transpose();
    L.colour[std::size_t(c)] = static_cast<std::uint8_t>(fcc_colour(s));
  });
  auto less_kji = [](const std::array<std::int32_t, 3>& a, const std::array<std::int32_t, 3>& b) {
    if (a[2] != b[2]) return a[2] < b[2];
    if (a[1] != b[1]) return a[1] < b[1];
    return a[0] < b[0];
  };
  CONDOR_CHECK_MSG(std::adjacent_find(sites.begin(), sites.end(),
                                      [&](const auto& a, const auto& b) {
                                        return !less_kji(a, b);
                                      }) == sites.end(),
                   "lattice sites are not sorted by (k, j, i) without duplicates");
  auto find_cell = [&](const std::array<std::int32_t, 3>& s) -> Index {
    auto it = std::lower_bound(sites.begin(), sites.end(), s, less_kji);
    if (it == sites.end() || *it != s) return -1;
    return static_cast<Index>(it - sites.begin());
  };

  // Springs from each cell to its positive-offset neighbours: spring_i < spring_j, sorted by i.
  std::vector<std::array<Index, 9>> partner(count);
  tbb::parallel_for(Index{0}, N, [&](Index c) {
    const auto& s = sites[std::size_t(c)];
    for (std::size_t o = 0; o < kPositiveOffsets.size(); ++o) {
      const auto& off = kPositiveOffsets[o];
      partner[std::size_t(c)][o] = find_cell({s[0] + off.di, s[1] + off.dj, s[2] + off.dk});
    }
  });
  std::size_t spring_count = 0;
  for (const auto& p : partner)
    for (Index j : p) spring_count += (j >= 0);
  L.spring_i.reserve(spring_count);
  L.spring_j.reserve(spring_count);
  L.kind.reserve(spring_count);
  for (Index c = 0; c < N; ++c) {
    for (std::size_t o = 0; o < kPositiveOffsets.size(); ++o) {
      const Index j = partner[std::size_t(c)][o];
      if (j < 0) continue;
      L.spring_i.push_back(c);
      L.spring_j.push_back(j);
      L.kind.push_back(kPositiveOffsets[o].kind);
    }
  }
  L.delta.assign(spring_count, params.delta);

  L.neighbour_count.assign(count, 0);
  L.neighbour.assign(count * kMaxNeighbours, -1);
  L.neighbour_spring.assign(count * kMaxNeighbours, -1);
  for (std::size_t s = 0; s < spring_count; ++s) {
    const Index a = L.spring_i[s], b = L.spring_j[s];
    for (auto [self, other] : {std::pair{a, b}, std::pair{b, a}}) {
      auto& slot = L.neighbour_count[std::size_t(self)];
      CONDOR_CHECK(slot < kMaxNeighbours);
      L.neighbour[std::size_t(self) * kMaxNeighbours + slot] = other;
      L.neighbour_spring[std::size_t(self) * kMaxNeighbours + slot] = static_cast<Index>(s);
      ++slot;
    }
  }
  return L;
}

void set_uniform_delta(Lattice& lattice, double delta) {
  require_delta(delta, "delta");
  std::fill(lattice.delta.begin(), lattice.delta.end(), delta);
}

void set_cell_delta(Lattice& lattice, const Eigen::VectorXd& cell_delta) {
  if (static_cast<std::size_t>(cell_delta.size()) != lattice.cells()) {
    throw InvalidInput("per-cell delta field has " + std::to_string(cell_delta.size()) +
                       " values for " + std::to_string(lattice.cells()) + " cells");
  }
  for (Eigen::Index c = 0; c < cell_delta.size(); ++c) {
    require_delta(cell_delta[c], "delta of cell " + std::to_string(c));
  }
  for (std::size_t s = 0; s < lattice.springs(); ++s) {
    lattice.delta[s] = 0.5 * (cell_delta[lattice.spring_i[s]] + cell_delta[lattice.spring_j[s]]);
  }
}

}  // namespace condor
