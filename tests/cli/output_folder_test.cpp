#include "diagrams/cli/output_folder.h"

#include <gtest/gtest.h>

namespace idlearn {
namespace {

TEST(OutputFolderTest, NamesBecomeOneFolderInsideOut) {
  EXPECT_EQ(DefaultOutputFolder("kuka_tables"), "out/kuka_tables");
  EXPECT_EQ(SafeFolderName("study-2.v1"), "study-2.v1");
  EXPECT_EQ(SafeFolderName("../x"), "___x");
  EXPECT_EQ(SafeFolderName(".."), "__");
  EXPECT_EQ(SafeFolderName(".hidden"), "_hidden");
  EXPECT_EQ(SafeFolderName("a/b\\\\c d"), "a_b__c_d");
  EXPECT_EQ(SafeFolderName("/etc"), "_etc");
  EXPECT_EQ(SafeFolderName(""), "_");
  EXPECT_EQ(SafeFolderName("\xc3\xa9t\xff"), "__t_");  // non-ASCII bytes, valid UTF-8 or not
}

}  // namespace
}  // namespace idlearn
