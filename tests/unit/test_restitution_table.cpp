// Unit tests of the restitution-table parser behind 'pair_coeff * * FILE names'.
#include "core/restitution_table.h"

#include <gtest/gtest.h>

#include <stdexcept>

using wetagg::RestitutionTable;

TEST(RestitutionTable, ParsesSymmetricTableWithComments)
{
  const auto t = RestitutionTable::parse("# DATE: 2026-12-12 CONTRIBUTOR: test\n"
                                         "\n"
                                         "granular granular 0.5   # dry\n"
                                         "agglomerate agglomerate 0.0\n"
                                         "granular agglomerate 0.25\n");
  EXPECT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t.get("granular", "granular"), 0.5);
  EXPECT_DOUBLE_EQ(t.get("agglomerate", "granular"), 0.25);
  EXPECT_TRUE(t.has("agglomerate", "agglomerate"));
  EXPECT_FALSE(t.has("glass", "granular"));
  EXPECT_THROW(t.get("glass", "granular"), std::out_of_range);
}

TEST(RestitutionTable, RejectsBadLinesNamingThem)
{
  EXPECT_THROW(RestitutionTable::parse("a b\n"), std::runtime_error);
  EXPECT_THROW(RestitutionTable::parse("a b c\n"), std::runtime_error);
  EXPECT_THROW(RestitutionTable::parse("a b 1.5\n"), std::runtime_error);
  EXPECT_THROW(RestitutionTable::parse("a b -0.1\n"), std::runtime_error);
  EXPECT_THROW(RestitutionTable::parse("a b 0.5x\n"), std::runtime_error);
  EXPECT_THROW(RestitutionTable::parse("a b 0.5\nb a 0.6\n"), std::runtime_error);
  try {
    RestitutionTable::parse("a a 0.5\n\na b 2\n");
    FAIL() << "no exception";
  } catch (const std::runtime_error &err) {
    EXPECT_NE(std::string(err.what()).find("line 3"), std::string::npos) << err.what();
  }
}

TEST(RestitutionTable, ShippedTableTwoFileParses)
{
  // the file shipped in potentials/ must parse and hold the paper's Table 2 values
  FILE *fp = fopen(WETAGG_POTENTIALS_DIR "/wetagg_table2.restitution", "r");
  ASSERT_NE(fp, nullptr);
  std::string text;
  char buf[1024];
  size_t got;
  while ((got = fread(buf, 1, sizeof(buf), fp)) > 0) text.append(buf, got);
  fclose(fp);
  const auto t = RestitutionTable::parse(text);
  EXPECT_DOUBLE_EQ(t.get("granular", "granular"), 0.5);          // e_g, Table 2
  EXPECT_DOUBLE_EQ(t.get("agglomerate", "agglomerate"), 0.0);    // e_a, Table 2
  EXPECT_TRUE(t.has("granular", "agglomerate"));
  EXPECT_DOUBLE_EQ(t.get("hl_disk", "hl_disk"), 0.9);            // Table 1 (H&L)
}
