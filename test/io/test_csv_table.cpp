// CsvTable: the header, numbers as std::ostream writes them, the column check.
#include <pcl_penalty_icp/io/csv_table.h>

#include <gtest/gtest.h>

#include <cstddef>
#include <stdexcept>
#include <string>

namespace {

using pcl_penalty_icp::io::CsvTable;

TEST(CsvTable, WritesLikeAStreamWithOneHeader)
{
  CsvTable table({"name", "n", "x", "stamp", "flag"});
  EXPECT_EQ(table.str(), "name,n,x,stamp,flag\n");
  table.row() << "a,b" << std::size_t(12) << 0.1234567891
              << CsvTable::digits(1700000000.123456, 15) << true;
  table.row() << std::string("c") << -3 << 2.5f << CsvTable::digits(1.0, 15) << false;
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.str(),
            "name,n,x,stamp,flag\n"
            "a;b,12,0.123457,1700000000.12346,1\n"
            "c,-3,2.5,1,0\n");
}

TEST(CsvTable, RowsMustFillEveryColumn)
{
  CsvTable table({"a", "b"}, 3);
  EXPECT_THROW(table << 1, std::logic_error); // no row() yet
  table.row() << 3.14159;
  EXPECT_THROW(table.str(), std::logic_error);
  table << 2.0;
  EXPECT_EQ(table.str(), "a,b\n3.14,2\n");
  table << 1;
  EXPECT_THROW(table.row(), std::logic_error);
}

} // namespace
