#pragma once
// Every dataset of two HDF5 files, recursively, must be identical (NaN equal to NaN):
// the resume and determinism tests' "same result, bit for bit".
#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "common/h5.hpp"

namespace fracpipe::test {

// Compares `a` with `b` dataset by dataset (doubles and integers) and expects more than
// `min_compared` double datasets, so that an empty or truncated file cannot pass.
inline void expect_same_h5(const std::string& a, const std::string& b, int min_compared) {
  common::H5Reader ra(a), rb(b);
  std::vector<std::string> stack{"/"};
  int compared = 0;
  while (!stack.empty()) {
    const std::string g = stack.back();
    stack.pop_back();
    for (const auto& name : ra.list(g)) {
      const std::string p = (g == "/" ? "" : g) + "/" + name;
      ASSERT_TRUE(rb.exists(p)) << p;
      std::vector<double> va;
      try {
        va = ra.read_double(p);
      } catch (const std::exception&) {
        stack.push_back(p);  // a group (or an integer dataset, compared here)
        try {
          EXPECT_EQ(ra.read_int(p), rb.read_int(p)) << p;
          stack.pop_back();
        } catch (const std::exception&) {
        }
        continue;
      }
      const auto vb = rb.read_double(p);
      ASSERT_EQ(va.size(), vb.size()) << p;
      for (std::size_t i = 0; i < va.size(); ++i)
        if (!(std::isnan(va[i]) && std::isnan(vb[i]))) {
          ASSERT_EQ(va[i], vb[i]) << p << "[" << i << "]";
        }
      ++compared;
    }
  }
  EXPECT_GT(compared, min_compared);
}

}  // namespace fracpipe::test
