#include <gtest/gtest.h>

#include <array>
#include <string>

#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/three_cornered_hat.hpp"

namespace resotherm::workflow {
namespace {

using Names = std::array<std::string, 3>;

TEST(HatColumns, ThreeNamesSplitAsACsvHeaderLine) {
  EXPECT_EQ(hat_columns("g1_g2,g2_g3,g3_g1"), (Names{"g1_g2", "g2_g3", "g3_g1"}));
  EXPECT_EQ(hat_columns(R"("g1,g2" ,g2_g3,"say ""c""")"), (Names{"g1,g2", "g2_g3", R"(say "c")"}));
}

TEST(HatColumns, AnythingElseIsARequestErrorNamingTheOption) {
  for (const char* bad : {"a,b", "a,b,c,d", "a,,c", R"("a,b,c)", R"("a"x,b,c)"}) {
    EXPECT_THROW(
        {
          try {
            hat_columns(bad);
          } catch (const RequestError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("--cols", 0), 0u) << e.what();
            throw;
          }
        },
        RequestError)
        << bad;
  }
}

}  // namespace
}  // namespace resotherm::workflow
