// Unit tests of StampMarks (core/stamp_marks.h): a new set starts with nothing marked,
// whatever the sets before marked, and grows to the items it is asked for.
#include "core/stamp_marks.h"

#include <gtest/gtest.h>

using wetagg::StampMarks;

TEST(StampMarks, ANewSetForgetsTheMarksBefore)
{
  StampMarks marks;
  marks.begin(5);
  marks.mark(1);
  marks.mark(4);
  EXPECT_TRUE(marks.marked(1));
  EXPECT_TRUE(marks.marked(4));
  EXPECT_FALSE(marks.marked(0));
  marks.begin(5);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(marks.marked(i)) << i;
  marks.mark(0);
  EXPECT_TRUE(marks.marked(0));
}

TEST(StampMarks, GrowsWithTheItems)
{
  StampMarks marks;
  marks.begin(2);
  marks.mark(1);
  marks.begin(10);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(marks.marked(i)) << i;
  marks.mark(9);
  EXPECT_TRUE(marks.marked(9));
}
