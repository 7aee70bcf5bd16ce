// The cell search must find exactly the pairs the O(N²) search finds.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "dem/cell_list.hpp"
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
