// Every command's --help, and the man page made from them (issue 7): each
// command and each of its options is in rangebrep.1.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Has;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;

// As make-man.py escapes it for roff.
std::string Roff(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
  }
  return out;
}

TEST(CliHelp, EveryCommandAndOptionIsInTheManPage) {
  const auto top = RunCli("--help");
  ASSERT_EQ(top.status, 0) << top.output;
  const std::string man_path =
      (std::filesystem::path(RANGEBREP_CLI).parent_path() / "rangebrep.1")
          .string();
  ASSERT_TRUE(std::filesystem::exists(man_path)) << man_path;
  const std::string man = ReadText(man_path);
  const std::regex command_line("\n  ([a-z]+)  +[A-Z]");
  std::vector<std::string> commands;
  for (std::sregex_iterator
           it(top.output.begin(), top.output.end(), command_line),
       end;
       it != end; ++it) {
    commands.push_back((*it)[1]);
  }
  EXPECT_GE(commands.size(), 8u) << top.output;
  const std::regex option("(--[a-z][a-z-]+)");
  for (const std::string& command : commands) {
    EXPECT_TRUE(Has(man, ".SS " + command));
    const auto help = RunCli(command + " --help");
    EXPECT_EQ(help.status, 0) << command;
    EXPECT_TRUE(Has(help.output, "Usage: ")) << command;
    int options = 0;
    for (std::sregex_iterator
             it(help.output.begin(), help.output.end(), option),
         end;
         it != end; ++it, ++options) {
      EXPECT_TRUE(Has(man, Roff((*it)[1]))) << command << " " << (*it)[1];
    }
    EXPECT_GE(options, 1) << command;
  }
  const auto version = RunCli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(Has(version.output, "rangebrep "));
}

}  // namespace
}  // namespace rangebrep
