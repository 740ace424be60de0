// Numbers and text in messages (cfd/format.hpp): what a message shows is what was meant, and a
// long message is not cut short.

#include <gtest/gtest.h>

#include <string>

#include "cfd/format.hpp"

namespace {

TEST(FormatNumber, SixSignificantDigitsWhateverTheMagnitude) {
  EXPECT_EQ(cfd::format_number(-1e-9), "-1e-09");  // std::to_string: "-0.000000"
  EXPECT_EQ(cfd::format_number(2.5e-4), "0.00025");
  EXPECT_EQ(cfd::format_number(101325.0), "101325");
  EXPECT_EQ(cfd::format_number(1.0 / 3.0), "0.333333");
}

TEST(FormatText, FormatsEachNumberAsAsked) {
  EXPECT_EQ(cfd::format_text("at t = %.6e s, %d cells, %s", 1.5e-3, 42, "slab 0"),
            "at t = 1.500000e-03 s, 42 cells, slab 0");
  EXPECT_EQ(cfd::format_text("%s", ""), "");
}

TEST(FormatText, KeepsALongMessageWhole) {
  const std::string long_name(1000, 'x');
  const std::string text = cfd::format_text("file '%s' at t = %.3e s", long_name.c_str(), 2.0);
  EXPECT_EQ(text, "file '" + long_name + "' at t = 2.000e+00 s");
}

}  // namespace
