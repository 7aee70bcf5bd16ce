// The cell search must find exactly the pairs the O(N²) search finds.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "dem/engine/cell_list.hpp"
#include "generators.hpp"

RC_GTEST_PROP(CellList, FindsExactlyTheBruteForcePairs, ()) {
  dem::Particles p;
  const int n = *rc::gen::inRange(0, 400);
  const double box = testgen::uniform(0.005, 0.05);
  for (int k = 0; k < n; ++k) {
    // Polydisperse (radius ratio up to 16) with a few particles far outside the cluster.
    const double r = testgen::uniform(0.125e-3, 2e-3);
    const double spread = (*rc::gen::inRange(0, 50) == 0) ? 20.0 : 1.0;
    p.add(testgen::vec(box * spread), r, 1308.0);
  }
  const double skin = testgen::uniform(0.0, 1e-3);
  dem::CellList cells;
  std::vector<dem::Pair> found;
  cells.find_pairs(p, skin, found);
  RC_ASSERT(found == dem::find_pairs_brute_force(p, skin));
}

TEST(CellList, TouchingParticlesOnCellBoundaries) {
  // A line of touching spheres at exactly one diameter spacing, straddling cell faces.
  dem::Particles p;
  for (int k = 0; k < 50; ++k) p.add({k * 2e-3, 0.0, 0.0}, 1e-3 + 1e-12, 1308.0);
  dem::CellList cells;
  std::vector<dem::Pair> found;
  cells.find_pairs(p, 0.0, found);
  EXPECT_EQ(found.size(), 49u);
  EXPECT_EQ(found, dem::find_pairs_brute_force(p, 0.0));
}

RC_GTEST_PROP(CellList, PartsTogetherFindExactlyTheBruteForcePairs, ()) {
  // Threads search in parts (bin once, then one part each): the parts' pairs, merged, must be
  // find_pairs()'s, whatever the number of parts and however they split the cells.
  dem::Particles p;
  const int n = *rc::gen::inRange(0, 300);
  const double box = testgen::uniform(0.005, 0.03);
  for (int k = 0; k < n; ++k) p.add(testgen::vec(box), testgen::uniform(0.25e-3, 2e-3), 1308.0);
  const double skin = testgen::uniform(0.0, 1e-3);
  const int parts = *rc::gen::inRange(1, 6);
  dem::CellList cells;
  cells.bin(p, skin);
  std::vector<dem::Pair> all, part;
  for (int k = 0; k < parts; ++k) {
    cells.find_part(skin, k, parts, part);
    all.insert(all.end(), part.begin(), part.end());
  }
  std::sort(all.begin(), all.end());
  RC_ASSERT(all == dem::find_pairs_brute_force(p, skin));
}

TEST(CellList, PartsShareTheWorkOfABedDenseBelowAndLooseAbove) {
  // Half the particles in the bottom eighth of a column, half in the rest: the bottom is 7 times
  // as dense. Equal shares of the particles would give the lower part 7 times the pairs of the
  // upper one (0.875 of them); equal shares of the candidate tests give each part about half.
  dem::Particles p;
  std::uint32_t state = 12345;
  auto unit = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0; };
  for (int k = 0; k < 3000; ++k) p.add({0.02 * unit(), 0.02 * unit(), 0.005 * unit()}, 0.5e-3, 1308.0);
  for (int k = 0; k < 3000; ++k) p.add({0.02 * unit(), 0.02 * unit(), 0.005 + 0.035 * unit()}, 0.5e-3, 1308.0);
  dem::CellList cells;
  cells.bin(p, 0.1e-3);
  std::vector<dem::Pair> lower, upper;
  cells.find_part(0.1e-3, 0, 2, lower);
  cells.find_part(0.1e-3, 1, 2, upper);
  ASSERT_GT(lower.size() + upper.size(), 1000u);
  const double share = static_cast<double>(lower.size()) / static_cast<double>(lower.size() + upper.size());
  EXPECT_NEAR(share, 0.5, 0.1) << lower.size() << " and " << upper.size() << " pairs";
}
