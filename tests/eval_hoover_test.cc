// The region metric of Hoover et al. (1996) on small hand-made label images;
// every expected count is worked out by hand in the comments.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "rangebrep/eval.h"

namespace rangebrep {
namespace {

// Rows of equal length; '.' = 0, a digit = that label.
std::vector<int> Grid(const std::vector<std::string>& rows) {
  std::vector<int> labels;
  for (const std::string& row : rows) {
    EXPECT_EQ(row.size(), rows[0].size());
    for (char c : row) labels.push_back(c == '.' ? 0 : c - '0');
  }
  return labels;
}

struct Counts {
  int correct, over, under, missed, noise;
};

void ExpectCounts(const HooverResult& r, const Counts& c) {
  EXPECT_EQ(r.correct, c.correct);
  EXPECT_EQ(r.over, c.over);
  EXPECT_EQ(r.under, c.under);
  EXPECT_EQ(r.missed, c.missed);
  EXPECT_EQ(r.noise, c.noise);
}

HooverResult Compare(const std::vector<int>& truth,
                     const std::vector<int>& machine, double tolerance = 0.8,
                     const std::vector<uint8_t>& counted = {}) {
  HooverOptions options;
  options.tolerance = tolerance;
  return CompareRegions(truth, machine, counted, options);
}

TEST(HooverTest, PerfectMatchWithOtherLabelNumbers) {
  // Four 3x3 true regions, the machine's the same pixels under other labels:
  // every O_mn = 9 = P_m = P_n, so 4 correct, nothing else.
  const auto truth = Grid({"111222",  //
                           "111222",  //
                           "111222",  //
                           "333444",  //
                           "333444",  //
                           "333444"});
  const auto machine = Grid({"555666",  //
                             "555666",  //
                             "555666",  //
                             "777888",  //
                             "777888",  //
                             "777888"});
  const HooverResult r = Compare(truth, machine);
  EXPECT_EQ(r.truth_regions, 4);
  EXPECT_EQ(r.machine_regions, 4);
  ExpectCounts(r, {4, 0, 0, 0, 0});
  ASSERT_EQ(r.correct_pairs.size(), 4u);
  EXPECT_EQ(r.correct_pairs[0].truth, 1);
  EXPECT_EQ(r.correct_pairs[0].machine, 5);
  EXPECT_EQ(r.correct_pairs[0].overlap, 9);
  EXPECT_EQ(r.correct_pairs[3].truth, 4);
  EXPECT_EQ(r.correct_pairs[3].machine, 8);
}

TEST(HooverTest, AllFiveCategoriesAtOnce) {
  // True n1 (12 px) = machine 1: correct.
  // True n2 (12 px) = machine 2 (8 px) + machine 3 (4 px): O = 8 >= 0.8*8,
  //   4 >= 0.8*4, sum 12 >= 0.8*12: over-segmentation.
  // True n3 (8 px) + n4 (8 px) = machine 4 (16 px): 8 >= 0.8*8 each, sum
  //   16 >= 0.8*16: under-segmentation.
  // True n5 (4 px): machine 0 there: missed.
  // True n6 (8 px) = machine 5: correct.
  // Machine 6 (8 px) lies on true background only: noise.
  const auto truth = Grid({"11112222",  //
                           "11112222",  //
                           "11112222",  //
                           "33334444",  //
                           "33334444",  //
                           "55..6666",  //
                           "55..6666",  //
                           "........"});
  const auto machine = Grid({"11112222",  //
                             "11112222",  //
                             "11113333",  //
                             "44444444",  //
                             "44444444",  //
                             "....5555",  //
                             "....5555",  //
                             "66666666"});
  const HooverResult r = Compare(truth, machine);
  EXPECT_EQ(r.truth_regions, 6);
  EXPECT_EQ(r.machine_regions, 6);
  ExpectCounts(r, {2, 1, 1, 1, 1});
  ASSERT_EQ(r.over_segmented.size(), 1u);
  EXPECT_EQ(r.over_segmented[0].label, 2);
  EXPECT_EQ(r.over_segmented[0].others, (std::vector<int>{2, 3}));
  ASSERT_EQ(r.under_segmented.size(), 1u);
  EXPECT_EQ(r.under_segmented[0].label, 4);
  EXPECT_EQ(r.under_segmented[0].others, (std::vector<int>{3, 4}));
  EXPECT_EQ(r.missed_labels, (std::vector<int>{5}));
  EXPECT_EQ(r.noise_labels, (std::vector<int>{6}));
  EXPECT_EQ(r.truth_sizes.at(2), 12);
  EXPECT_EQ(r.machine_sizes.at(4), 16);
}

TEST(HooverTest, OneTrueRegionSplitInTwoIsOverSegmentation) {
  // True 1 (18 px) is machine 1 (9 px) + machine 2 (9 px): neither alone
  // reaches 0.8*18 = 14.4, so no correct one; each lies wholly in true 1
  // (9 >= 0.8*9) and together 18 >= 14.4: one over-segmentation. True 2 =
  // machine 3: correct.
  const auto truth = Grid({"111222",  //
                           "111222",  //
                           "111222",  //
                           "111222",  //
                           "111222",  //
                           "111222"});
  const auto machine = Grid({"111333",  //
                             "111333",  //
                             "111333",  //
                             "222333",  //
                             "222333",  //
                             "222333"});
  ExpectCounts(Compare(truth, machine), {1, 1, 0, 0, 0});
}

TEST(HooverTest, TwoTrueRegionsMergedIsUnderSegmentation) {
  // The previous case with the images swapped: machine 1 (18 px) covers true
  // 1 (9 px) and true 2 (9 px) wholly, 18 >= 0.8*18: one under-segmentation;
  // machine 2 = true 3: correct.
  const auto truth = Grid({"111333",  //
                           "111333",  //
                           "111333",  //
                           "222333",  //
                           "222333",  //
                           "222333"});
  const auto machine = Grid({"111222",  //
                             "111222",  //
                             "111222",  //
                             "111222",  //
                             "111222",  //
                             "111222"});
  ExpectCounts(Compare(truth, machine), {1, 0, 1, 0, 0});
}

TEST(HooverTest, UncoveredTrueRegionIsMissed) {
  // True 2 (4 px) has no machine pixel: missed. True 1 (12 px) = machine 1.
  const auto truth = Grid({"1111..",  //
                           "1111..",  //
                           "1111..",  //
                           "......",  //
                           "....22",  //
                           "....22"});
  const auto machine = Grid({"1111..",  //
                             "1111..",  //
                             "1111..",  //
                             "......",  //
                             "......",  //
                             "......"});
  const HooverResult r = Compare(truth, machine);
  ExpectCounts(r, {1, 0, 0, 1, 0});
  EXPECT_EQ(r.missed_labels, (std::vector<int>{2}));
}

TEST(HooverTest, TrueRegionShatteredIntoSmallPiecesIsMissedAndTheyAreNoise) {
  // True 1 (8 px) covered by machine 1, 2, 3 with O = 2, 2, 4 px, each
  // piece half over the background (P_m = 4, 4, 8): O/P_m = 0.5 < 0.8 for
  // every piece and O/P_n <= 0.5, so nothing else applies: true 1 missed,
  // the three pieces noise.
  const auto truth = Grid({"..1111..",  //
                           "..1111..",  //
                           "........"});
  const auto machine = Grid({".112333.",  //
                             ".112333.",  //
                             "..2233.."});
  ExpectCounts(Compare(truth, machine), {0, 0, 0, 1, 3});
}

TEST(HooverTest, RegionOverBackgroundIsNoise) {
  // Machine 2 (4 px) lies on true background only: noise. Machine 1 = true 1.
  const auto truth = Grid({"111...",  //
                           "111...",  //
                           "......"});
  const auto machine = Grid({"111.22",  //
                             "111.22",  //
                             "......"});
  const HooverResult r = Compare(truth, machine);
  ExpectCounts(r, {1, 0, 0, 0, 1});
  EXPECT_EQ(r.noise_labels, (std::vector<int>{2}));
}

TEST(HooverTest, CorrectComesFirstSoASmallPieceIsNoiseNotOver) {
  // True 1 (10 px) = machine 1 (9 px) + machine 2 (1 px). Machine 1 is a
  // correct detection (9 >= 0.8*9, 9 >= 0.8*10). Machine 2 would join an
  // over-segmentation of true 1, but true 1 is taken: machine 2 is noise.
  const auto truth = Grid({"11111",  //
                           "11111"});
  const auto machine = Grid({"11111",  //
                             "11112"});
  ExpectCounts(Compare(truth, machine), {1, 0, 0, 0, 1});
}

// A 10x10 true region (100 px) with a machine region on its first k pixels.
void BorderlineCase(int k, double tolerance, const Counts& expected) {
  const std::vector<int> truth(100, 1);
  std::vector<int> machine(100, 0);
  for (int i = 0; i < k; ++i) machine[i] = 7;
  ExpectCounts(Compare(truth, machine, tolerance), expected);
}

TEST(HooverTest, BorderlineOverlapOnTheTrueSide) {
  // O = k, P_m = k (O >= 0.8 P_m always), P_n = 100: correct iff k >= 80.
  BorderlineCase(81, 0.8, {1, 0, 0, 0, 0});  // 0.81 just above
  BorderlineCase(80, 0.8, {1, 0, 0, 0, 0});  // exactly T counts (>=)
  // 0.79 just below: true region missed, machine region noise.
  BorderlineCase(79, 0.8, {0, 0, 0, 1, 1});
}

TEST(HooverTest, MachineRegionSpillingOverBackgroundCountsEveryPixel) {
  // True 1 = 8 px (the 4x2 block). Machine 1 covers it and s background
  // pixels, so O = 8 and P_m = 8 + s: correct iff 8 >= 0.8 * (8 + s), i.e.
  // s <= 2. Counting only the pixels over true regions would give P_m = 8.
  const auto truth = Grid({"1111...",  //
                           "1111...",  //
                           "......."});
  const auto spill2 = Grid({"11111..",    //
                            "11111..",    //
                            "......."});  // P_m = 10: 8 >= 8, correct
  const auto spill3 = Grid({"11111..",    //
                            "111111.",    //
                            "......."});  // P_m = 11: 8 < 8.8
  ExpectCounts(Compare(truth, spill2), {1, 0, 0, 0, 0});
  ExpectCounts(Compare(truth, spill3), {0, 0, 0, 1, 1});
}

TEST(HooverTest, UncountedPixelsAreLeftOutOfBothImages) {
  // As the spill3 case above, but the 3 spilled pixels are not counted (the
  // scanner measured nothing there): P_m = 8 again, so correct.
  const auto truth = Grid({"1111...",  //
                           "1111...",  //
                           "......."});
  const auto machine = Grid({"11111..",  //
                             "111111.",  //
                             "......."});
  std::vector<uint8_t> counted(truth.size(), 1);
  counted[4] = counted[7 + 4] = counted[7 + 5] = 0;
  const HooverResult r = Compare(truth, machine, 0.8, counted);
  ExpectCounts(r, {1, 0, 0, 0, 0});
  EXPECT_EQ(r.machine_sizes.at(1), 8);
}

TEST(HooverTest, ToleranceChangesTheOutcome) {
  // O = 70 of P_n = 100: below 0.8 (missed + noise), at 0.7 correct.
  BorderlineCase(70, 0.8, {0, 0, 0, 1, 1});
  BorderlineCase(70, 0.7, {1, 0, 0, 0, 0});
  // The over-segmentation case of above needs sum >= T * 18 and each piece
  // >= T * 9: with 1 pixel of each 9-pixel piece moved to background...
  const auto truth = Grid({"111...",  //
                           "111...",  //
                           "111...",  //
                           "111...",  //
                           "111...",  //
                           "111..."});
  const auto machine = Grid({"1111..",  //
                             "111...",  //
                             "11....",  //
                             "222...",  //
                             "222...",  //
                             "2222.."});
  // ... piece 1 has 8 of its 9 px in true 1 (the row-2 gap leaves true 1's
  // pixel there uncovered), piece 2 has 9 of 10: O/P = 0.889 and 0.9, sum
  // 17 of 18 = 0.944: over at 0.8 and at 0.85, but at 0.9 piece 1 fails
  // (8 < 8.1) and true 1 is missed, both pieces noise.
  ExpectCounts(Compare(truth, machine, 0.8), {0, 1, 0, 0, 0});
  ExpectCounts(Compare(truth, machine, 0.85), {0, 1, 0, 0, 0});
  ExpectCounts(Compare(truth, machine, 0.9), {0, 0, 0, 1, 2});
}

TEST(HooverTest, EmptyImagesHaveNoRegions) {
  const std::vector<int> zeros(16, 0);
  const HooverResult r = Compare(zeros, zeros);
  EXPECT_EQ(r.truth_regions, 0);
  EXPECT_EQ(r.machine_regions, 0);
  ExpectCounts(r, {0, 0, 0, 0, 0});
}

TEST(HooverTest, RefusesBadInput) {
  const std::vector<int> a(4, 1), b(5, 1), neg = {1, -1, 0, 0};
  EXPECT_THROW(Compare(a, b), std::invalid_argument);
  EXPECT_THROW(Compare(a, neg), std::invalid_argument);
  EXPECT_THROW(Compare(a, a, 0.8, std::vector<uint8_t>(3, 1)),
               std::invalid_argument);
  EXPECT_THROW(Compare(a, a, 0.5), std::invalid_argument);
  EXPECT_THROW(Compare(a, a, 1.01), std::invalid_argument);
  EXPECT_NO_THROW(Compare(a, a, 1.0));
  HooverOptions options;
  EXPECT_NO_THROW(options.Check());
  EXPECT_DOUBLE_EQ(options.tolerance, 0.8);
}

}  // namespace
}  // namespace rangebrep
