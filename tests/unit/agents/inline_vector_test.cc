// InlineVector constructs exactly the elements it holds and destroys exactly those: a type that
// counts its constructions and destructions, against the calls made.
#include "agents/core/base/inline_vector.h"

#include <gtest/gtest.h>

namespace datri {
namespace {

struct Counted {
  static inline int constructed = 0, destroyed = 0;
  int value = 7;
  Counted() { ++constructed; }
  explicit Counted(int v) : value(v) { ++constructed; }
  Counted(const Counted& o) : value(o.value) { ++constructed; }
  Counted& operator=(const Counted&) = default;
  ~Counted() { ++destroyed; }
};

TEST(InlineVector, ConstructsOnlyTheElementsItHolds) {
  Counted::constructed = Counted::destroyed = 0;
  {
    InlineVector<Counted, 16> v;
    EXPECT_EQ(Counted::constructed, 0) << "no slot is constructed up front";
    v.emplace_back(1);
    v.push_back(Counted(2));  // the temporary and its copy
    v.emplace_back(3);
    EXPECT_EQ(v.size(), 3u);
    EXPECT_EQ(Counted::constructed - Counted::destroyed, 3);
    EXPECT_EQ(v[0].value + v[1].value + v[2].value, 6);
    v[1] = v[2];
    v.truncate(2);
    EXPECT_EQ(Counted::constructed - Counted::destroyed, 2);
    EXPECT_EQ(v[1].value, 3);
    int sum = 0;
    for (const Counted& c : v) sum += c.value;
    EXPECT_EQ(sum, 4);
  }
  EXPECT_EQ(Counted::constructed, Counted::destroyed) << "every held element destroyed once";

  InlineVector<Counted, 4> sized(3);
  EXPECT_EQ(sized.size(), 3u);
  EXPECT_EQ(sized[2].value, 7) << "default-constructed";
}

TEST(InlineVector, RefusesMoreThanItsCapacity) {
  InlineVector<int, 2> v;
  v.push_back(1);
  v.push_back(2);
  EXPECT_DEATH(v.push_back(3), "capacity");
}

}  // namespace
}  // namespace datri
