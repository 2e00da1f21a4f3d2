#include "enum_names.h"

#include <gtest/gtest.h>

namespace {
enum class Fruit { apple, pear, fig };
const nk::EnumNames<Fruit> kFruit{"fruit", {{Fruit::apple, "apple", {"a"}}, {Fruit::pear, "pear"}, {Fruit::fig, "fig"}}};

TEST(EnumNames, NameAndParseRoundTripAndAliases) {
  for (Fruit f : {Fruit::apple, Fruit::pear, Fruit::fig}) EXPECT_EQ(kFruit.parse(kFruit.name(f)), f);
  EXPECT_EQ(kFruit.parse("a"), Fruit::apple);
  EXPECT_EQ(kFruit.names(), (std::vector<std::string>{"apple", "pear", "fig"}));
  EXPECT_EQ(kFruit.all_spellings(), (std::vector<std::string>{"apple", "a", "pear", "fig"}));
}

TEST(EnumNames, UnknownNameListsEverySpelling) {
  try {
    kFruit.parse("plum");
    FAIL() << "plum parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown fruit 'plum': expected apple (a), pear or fig");
  }
}
}  // namespace
