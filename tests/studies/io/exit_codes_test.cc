// Exit codes are classified by the exception's class, not defaulted (studies/io/exit_codes.h):
// input errors 1, failed work 2, refusals 3, programmer errors 4; worker pools carry the
// exception out whole, so its class survives the thread.
#include "studies/io/exit_codes.h"

#include <future>
#include <new>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <gtest/gtest.h>

#include "core/config/yaml_reader.h"

namespace roverhm {
namespace {

int CodeOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return ExitCodeOf(x);
  }
  return -1;
}

TEST(ExitCodes, EachClassHasItsCode) {
  EXPECT_EQ(ExitCodeOf(std::invalid_argument("bad flag")), kExitBadInput);
  EXPECT_EQ(ExitCodeOf(ConfigError("c.yaml:1:1: bad")), kExitBadInput);
  EXPECT_EQ(ExitCodeOf(std::domain_error("bad value")), kExitBadInput);
  EXPECT_EQ(ExitCodeOf(WorkFailedError("solver")), kExitWorkFailed);
  EXPECT_EQ(ExitCodeOf(std::runtime_error("cannot write: No space left on device")), kExitWorkFailed);
  EXPECT_EQ(ExitCodeOf(std::system_error(std::make_error_code(std::errc::no_space_on_device))), kExitWorkFailed);
  EXPECT_EQ(ExitCodeOf(std::bad_alloc()), kExitWorkFailed);
  EXPECT_EQ(ExitCodeOf(OutputRefusedError("exists")), kExitRefused);
  EXPECT_EQ(ExitCodeOf(std::logic_error("AdvanceTo before Reset")), kExitInternal);
  EXPECT_EQ(ExitCodeOf(std::out_of_range("vector::at")), kExitInternal);
  EXPECT_STREQ(ExitCodeWord(kExitInternal), "internal error");
}

TEST(ExitCodes, WorkerErrorsKeepTheFirstExceptionWhole) {
  WorkerErrors errors;
  std::thread a([&] {
    try {
      throw OutputRefusedError("locked");
    } catch (...) {
      errors.Capture();
    }
  });
  a.join();
  std::thread b([&] {
    try {
      throw std::invalid_argument("second");
    } catch (...) {
      errors.Capture();
    }
  });
  b.join();
  ASSERT_TRUE(errors.any());
  EXPECT_EQ(CodeOf(errors.first()), kExitRefused);
  EXPECT_THROW(errors.RethrowIfAny(), OutputRefusedError);
}

TEST(ExitCodes, ContextKeepsTheClass) {
  for (const auto& [e, code] : std::vector<std::pair<std::exception_ptr, int>>{
           {std::make_exception_ptr(std::invalid_argument("x")), kExitBadInput},
           {std::make_exception_ptr(WorkFailedError("x")), kExitWorkFailed},
           {std::make_exception_ptr(OutputRefusedError("x")), kExitRefused},
           {std::make_exception_ptr(std::logic_error("x")), kExitInternal},
           {std::make_exception_ptr(std::bad_alloc()), kExitWorkFailed}}) {
    try {
      RethrowWithContext(e, "reproduce: straight nominal: ");
    } catch (const std::exception& x) {
      EXPECT_EQ(ExitCodeOf(x), code) << x.what();
      EXPECT_EQ(std::string(x.what()).rfind("reproduce: straight nominal: ", 0), 0u) << x.what();
    }
  }
}

}  // namespace
}  // namespace roverhm
