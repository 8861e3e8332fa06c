// Unit tests of the forward communication's messages of changed rows (core/changed_rows.h):
// what the receiver holds after a message, and that a message never outgrows 1 + n * width
// numbers, the room a receive buffer of (width + 1) numbers per atom leaves.
#include "core/changed_rows.h"

#include <gtest/gtest.h>

#include <vector>

using wetagg::pack_changed_rows;
using wetagg::unpack_changed_rows;

namespace {
constexpr int WIDTH = 3;

// the owner's rows (atom a: 10a, 10a + 1, 10a + 2) and a send list of n atoms
std::vector<double> owner_rows(int atoms)
{
  std::vector<double> rows(WIDTH * atoms);
  for (int a = 0; a < atoms; ++a)
    for (int k = 0; k < WIDTH; ++k) rows[WIDTH * a + k] = 10.0 * a + k;
  return rows;
}

// sends list's rows for which changed() holds into ghost rows first.. of 'ghosts', which
// start at -1; returns the message's length
template <class Changed>
int send(const std::vector<int> &list, const std::vector<double> &rows, Changed changed,
         std::vector<double> &ghosts, int first)
{
  const int n = static_cast<int>(list.size());
  std::vector<double> buf((WIDTH + 1) * n + 1, -7.0);
  const int m = pack_changed_rows(n, list.data(), rows.data(), WIDTH, changed, buf.data());
  EXPECT_LE(m, 1 + n * WIDTH);
  unpack_changed_rows(n, first, buf.data(), WIDTH, [&](int i, const double *row) {
    for (int k = 0; k < WIDTH; ++k) ghosts[WIDTH * i + k] = row[k];
  });
  return m;
}
}    // namespace

// A few changed atoms of a long list: only their rows travel, each with its place in the
// list, and the other ghosts keep what they held.
TEST(ChangedRows, OnlyTheChangedRowsTravel)
{
  const auto rows = owner_rows(20);
  const std::vector<int> list = {4, 9, 0, 17, 12, 3, 8, 19};
  std::vector<double> ghosts(WIDTH * 30, -1.0);
  const int m = send(list, rows, [](int a) { return a == 17 || a == 3; }, ghosts, 20);
  EXPECT_EQ(m, 1 + 2 * (1 + WIDTH));
  for (int k = 0; k < static_cast<int>(list.size()); ++k) {
    const int g = 20 + k;
    const bool sent = list[k] == 17 || list[k] == 3;
    for (int c = 0; c < WIDTH; ++c)
      EXPECT_EQ(ghosts[WIDTH * g + c], sent ? rows[WIDTH * list[k] + c] : -1.0) << "ghost " << g;
  }
}

// Nothing changed: the message is its count alone, and no ghost changes.
TEST(ChangedRows, NothingChangedSendsTheCountAlone)
{
  const auto rows = owner_rows(5);
  const std::vector<int> list = {1, 2, 3};
  std::vector<double> ghosts(WIDTH * 8, -1.0);
  EXPECT_EQ(send(list, rows, [](int) { return false; }, ghosts, 5), 1);
  for (const double g : ghosts) EXPECT_EQ(g, -1.0);
}

// Where the changed rows with their places would be longer than every row, every row
// travels (at every count of changed atoms, up to all of them).
TEST(ChangedRows, ManyChangedRowsSendThemAll)
{
  const auto rows = owner_rows(12);
  const std::vector<int> list = {11, 0, 5, 7, 2, 9};
  const int n = static_cast<int>(list.size());
  for (int changed_count = 0; changed_count <= n; ++changed_count) {
    std::vector<double> ghosts(WIDTH * 20, -1.0);
    auto changed = [&](int a) {
      for (int k = 0; k < changed_count; ++k)
        if (list[k] == a) return true;
      return false;
    };
    const int m = send(list, rows, changed, ghosts, 12);
    const bool all = changed_count * (1 + WIDTH) > n * WIDTH;
    EXPECT_EQ(m, all ? 1 + n * WIDTH : 1 + changed_count * (1 + WIDTH)) << changed_count << " changed";
    for (int k = 0; k < n; ++k) {
      const bool holds = all || k < changed_count;
      for (int c = 0; c < WIDTH; ++c)
        EXPECT_EQ(ghosts[WIDTH * (12 + k) + c], holds ? rows[WIDTH * list[k] + c] : -1.0);
    }
  }
}

// A swap of no atoms: no message (comm_style tiled sends what pack returns to a receive of
// 0 numbers), and LAMMPS still asks to unpack, from a buffer that holds no message.
TEST(ChangedRows, AnEmptySwapReadsNothing)
{
  const double rows[WIDTH] = {1.0, 2.0, 3.0};
  double buf[4] = {-7.0, -7.0, -7.0, -7.0};
  EXPECT_EQ(pack_changed_rows(0, nullptr, rows, WIDTH, [](int) { return true; }, buf), 0);
  EXPECT_EQ(buf[0], -7.0);
  const double garbage[1] = {5.0};
  int stored = 0;
  unpack_changed_rows(0, 3, garbage, WIDTH, [&](int, const double *) { ++stored; });
  EXPECT_EQ(stored, 0);
}
