// Times SizeNeighborList::build (src/core/size_neighbors.h), the pair style's per-step
// search for the pairs within contact (neighbors contacts) or within its skin (neighbors
// own), alone: no LAMMPS, one core. A benchmark, not a test: it reports figures.
//
//   bench_neighbor_build [--particles N] [--fraction NU] [--skin S] [--repeats R]
//                        [--dimension 2|3] [--seed K] [--check 1]
//
// N disks (or spheres) of diameter 1 at uniform random places in a periodic square (or
// cube) box of solid fraction NU, with their periodic images within 1.5 diameters of the
// box as ghosts, as a rank holds them in the granular phase. Prints the median and the
// fastest of R builds, per build and per particle (owned and ghosts), and the list's pair
// count and a checksum of its pairs in order, so that two versions of the build can be
// checked for the same list and timed on the same configuration. --check 1 also tries every
// pair with an owned particle one by one (slow: for a few thousand particles) and stops with
// an error unless the list holds exactly those pairs.
#include "core/size_neighbors.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {
struct Options {
  int particles = 10000, repeats = 300, dimension = 2;
  double fraction = 0.65, skin = 0.0;
  unsigned seed = 4928459;
  bool check = false;
};

[[noreturn]] void usage(const char *why)
{
  std::fprintf(stderr, "ERROR: %s\nusage: bench_neighbor_build [--particles N] [--fraction NU] [--skin S] "
               "[--repeats R] [--dimension 2|3] [--seed K] [--check 1]\n", why);
  std::exit(2);
}

Options parse(int argc, char **argv)
{
  Options o;
  for (int a = 1; a < argc; a += 2) {
    if (a + 1 >= argc) usage((std::string("option ") + argv[a] + " needs a value").c_str());
    const std::string key = argv[a];
    char *end = nullptr;
    const double value = std::strtod(argv[a + 1], &end);
    if (end == argv[a + 1] || *end != '\0')
      usage((std::string("value '") + argv[a + 1] + "' of " + key + " is not a number").c_str());
    if (key == "--particles" && value >= 1 && value <= 1e8) o.particles = static_cast<int>(value);
    else if (key == "--fraction" && value > 0.0 && value < 1.0) o.fraction = value;
    else if (key == "--skin" && value >= 0.0 && value <= 2.0) o.skin = value;
    else if (key == "--repeats" && value >= 1 && value <= 1e6) o.repeats = static_cast<int>(value);
    else if (key == "--dimension" && (value == 2 || value == 3)) o.dimension = static_cast<int>(value);
    else if (key == "--seed" && value >= 0 && value < 4294967296.0) o.seed = static_cast<unsigned>(value);
    else if (key == "--check" && (value == 0 || value == 1)) o.check = value == 1;
    else usage((std::string("bad option or value: ") + key + " " + argv[a + 1]).c_str());
  }
  return o;
}
}    // namespace

int main(int argc, char **argv)
{
  const Options o = parse(argc, argv);
  const int dim = o.dimension;
  // box edge for the solid fraction: N pi/4 / L^2 (disks) or N pi/6 / L^3 (spheres)
  const double volume = o.particles * (dim == 2 ? M_PI / 4.0 : M_PI / 6.0) / o.fraction;
  const double edge = std::pow(volume, 1.0 / dim);
  std::mt19937 gen(o.seed);
  std::uniform_real_distribution<double> at(0.0, edge);
  std::vector<double> xyz;
  for (int p = 0; p < o.particles; ++p)
    for (int d = 0; d < 3; ++d) xyz.push_back(d < dim ? at(gen) : 0.0);
  // the periodic images within 'margin' of the box
  const double margin = 1.5;
  const int nowned = o.particles;
  for (int p = 0; p < nowned; ++p)
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sz = (dim == 3 ? -1 : 0); sz <= (dim == 3 ? 1 : 0); ++sz) {
          if (!sx && !sy && !sz) continue;
          const int shift[3] = {sx, sy, sz};
          double image[3];
          bool near = true;
          for (int d = 0; d < 3; ++d) {
            image[d] = xyz[3 * p + d] + shift[d] * edge;
            if (d < dim) near = near && image[d] > -margin && image[d] < edge + margin;
          }
          if (near) xyz.insert(xyz.end(), image, image + 3);
        }
  const int nall = static_cast<int>(xyz.size() / 3);
  std::vector<const double *> rows(nall);
  for (int p = 0; p < nall; ++p) rows[p] = &xyz[3 * static_cast<std::size_t>(p)];
  const std::vector<double> radius(nall, 0.5);

  wetagg::SizeNeighborList list;
  std::vector<double> micro;
  for (int r = 0; r < o.repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    list.build(rows.data(), radius.data(), nowned, nall, o.skin);
    const auto stop = std::chrono::steady_clock::now();
    micro.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }
  std::sort(micro.begin(), micro.end());
  long long pairs = 0;
  unsigned long long checksum = 1469598103934665603ULL;    // FNV-1a over (i, j) in list order
  for (int i = 0; i < list.owned(); ++i)
    for (int k = 0; k < list.count(i); ++k) {
      ++pairs;
      for (const int v : {i, list.neighbors(i)[k]}) checksum = (checksum ^ static_cast<unsigned>(v)) * 1099511628211ULL;
    }
  const double median = micro[micro.size() / 2];
  std::printf("particles %d (owned) + %d (images), dimension %d, fraction %.3f, skin %.3f, %d repeats\n",
              nowned, nall - nowned, dim, o.fraction, o.skin, o.repeats);
  std::printf("build: median %.1f us (%.1f ns per particle), fastest %.1f us\n", median,
              1000.0 * median / nall, micro.front());
  std::printf("pairs %lld, checksum %016llx\n", pairs, checksum);
  if (!o.check) return 0;
  // every pair (i, j > i) with i owned, within r_i + r_j + skin, in the list's order
  std::vector<std::pair<int, int>> expected, listed;
  for (int i = 0; i < nowned; ++i)
    for (int j = i + 1; j < nall; ++j) {
      double rsq = 0.0;
      for (int d = 0; d < 3; ++d) rsq += (rows[i][d] - rows[j][d]) * (rows[i][d] - rows[j][d]);
      const double cut = radius[i] + radius[j] + o.skin;
      if (rsq <= cut * cut) expected.emplace_back(i, j);
    }
  for (int i = 0; i < list.owned(); ++i)
    for (int k = 0; k < list.count(i); ++k) listed.emplace_back(i, list.neighbors(i)[k]);
  if (listed != expected) {
    std::fprintf(stderr, "ERROR: the list holds %zu pairs, trying every pair finds %zu (or another order)\n",
                 listed.size(), expected.size());
    return 1;
  }
  std::printf("check: the list holds every pair within the cutoff, %zu, in ascending order\n", listed.size());
  return 0;
}
