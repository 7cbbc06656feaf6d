// Ordering bones parents-first, and rejecting skeletons that are not forests.
#include "kinema/runtime/parents_first_order.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "kinema/runtime/error.h"

using namespace kinema;

namespace {

Skeleton with_parents(const std::vector<int>& parents) {
  Skeleton s(parents.size());
  for (size_t i = 0; i < parents.size(); ++i) s[i].parent = parents[i];
  return s;
}

// Position of each bone in the order.
std::vector<int> positions(const std::vector<int>& order) {
  std::vector<int> at(order.size(), -1);
  for (size_t k = 0; k < order.size(); ++k) at[order[k]] = static_cast<int>(k);
  return at;
}

}  // namespace

TEST(ParentsFirstOrder, ListsEveryBoneOnce) {
  std::vector<int> order = parents_first_order(with_parents({3, -1, 1, 2, -1}));
  std::sort(order.begin(), order.end());
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ParentsFirstOrder, PutsParentsBeforeChildrenListedFirst) {
  // 0 <- 3 <- 2 <- 1 (root): children come before parents in the list.
  const std::vector<int> parents = {3, -1, 1, 2, -1};
  const std::vector<int> at = positions(parents_first_order(with_parents(parents)));
  for (size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < 0) continue;
    EXPECT_LT(at[parents[i]], at[i]) << "bone " << i;
  }
}

TEST(ParentsFirstOrder, KeepsAnAlreadySortedListAsIs) {
  EXPECT_EQ(parents_first_order(with_parents({-1, 0, 1, 0})), (std::vector<int>{0, 1, 2, 3}));
}

TEST(ParentsFirstOrder, RejectsParentCycle) {
  EXPECT_THROW(parents_first_order(with_parents({-1, 2, 3, 1})), Error);
}

TEST(ParentsFirstOrder, RejectsBoneThatIsItsOwnParent) {
  EXPECT_THROW(parents_first_order(with_parents({0})), Error);
}

TEST(ParentsFirstOrder, RejectsParentIndexPastTheEnd) {
  EXPECT_THROW(parents_first_order(with_parents({-1, 2})), Error);
}

TEST(ParentsFirstOrder, RejectsNegativeParentOtherThanMinusOne) {
  EXPECT_THROW(parents_first_order(with_parents({-1, -2})), Error);
}

TEST(ParentsFirstOrder, NamesTheBoneInTheError) {
  try {
    parents_first_order(with_parents({-1, 7}));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.place(), "bone 1");
    EXPECT_NE(e.problem().find("7"), std::string::npos);
  }
}
