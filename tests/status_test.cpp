#include <gtest/gtest.h>

#include "pwmesh/status.h"

namespace pwmesh {
namespace {

Result<int> half(int v) {
  if (v % 2) return errorStatus(StatusCode::InvalidArgument, "odd value " + std::to_string(v));
  return v / 2;
}

Status chain(int v) {
  Result<int> r = half(v);
  if (!r) return r.status().withContext("chain");
  return Status::ok();
}

TEST(Status, ResultCarriesValueOrError) {
  auto ok = half(8);
  ASSERT_TRUE(ok.isOk());
  EXPECT_EQ(*ok, 4);
  auto bad = half(3);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(bad.status().message(), "odd value 3");
}

TEST(Status, ContextPrefixesMessage) {
  Status s = chain(5);
  EXPECT_FALSE(s.isOk());
  EXPECT_EQ(s.message(), "chain: odd value 5");
  EXPECT_TRUE(chain(4).isOk());
}

}  // namespace
}  // namespace pwmesh
