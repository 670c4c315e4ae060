// SPDX-License-Identifier: MIT
// The bad-input rules of chat-train (issues #6 and #7): every malformed file gives one line
// `file:line:col: error: ...`, exit status 2, no output file, and an existing output left untouched.
// Runs the tool in-process (chat_train::run), the same code as the binary.
#include <catch2/catch.hpp>

#include "tools/tools_test_util.hpp"

#include <filesystem>
#include <string>
#include <utility>

using tools_test::data;
using tools_test::run;

namespace {

struct BadCase {
  const char* file;
  const char* where;  // "line:col"
  const char* message;
};

// Each file in tests/tools/data/bad/ read by `convert`, with the position and message it must produce.
const BadCase BAD_INPUTS[] = {
    {"empty.csv", "1:1", "empty file (expected '# chatrl-demo v1 domain=... features=... actions=...')"},
    {"no_meta.csv", "1:1", "the first line must be '# chatrl-demo v1 domain=<name> features=<n> actions=<m>'"},
    {"bad_version.csv", "1:15", "unsupported demonstration format 'v2' (this chat-train reads v1)"},
    {"missing_actions.csv", "1:39", "missing actions=<m> on the chatrl-demo line"},
    {"missing_features.csv", "1:43", "missing features=<n> on the chatrl-demo line"},
    {"missing_header.csv", "3:1", "missing header row (feature names, then 'action')"},
    {"duplicate_header.csv", "2:3", "duplicate column name 'x' (first at column 1)"},
    {"action_not_last.csv", "2:3", "'action' must be the last column"},
    {"feature_count.csv", "2:1", "header names 2 features but the first line says features=3"},
    {"too_few_columns.csv", "4:4", "expected 3 columns (as the header), got 2"},
    {"too_many_columns.csv", "4:7", "expected 3 columns (as the header), got 4"},
    {"not_a_number.csv", "4:3", "not a number: 'abc'"},
    {"empty_field.csv", "3:3", "empty field where a number is expected"},
    {"nan.csv", "3:3", "not a finite number: 'nan'"},
    {"inf.csv", "3:1", "not a finite number: '-inf'"},
    {"overflow.csv", "3:1", "number out of the range of a double: '1e400'"},
    {"unknown_action.csv", "3:5", "unknown action id 3 (actions=3: ids 0..2)"},
    {"action_not_integer.csv", "3:5", "action must be an integer id, got '1.5'"},
    {"negative_episode.csv", "3:1", "episode -1 out of range [0, 9007199254740992]"},
    {"unterminated_quote.csv", "3:1", "unterminated quoted field (a field cannot span lines)"},
    {"control_character.csv", "3:4", "unexpected control character 0x00"},
    {"missing_value.arff", "7:3", "missing values ('?') are not supported"},
    {"nominal_feature.arff", "2:12", "nominal attribute 'outlook' is not supported: state features are numeric"},
    {"unknown_class.arff", "5:3", "unknown action 'maybe' (not a value of the class attribute)"},
    {"duplicate_attribute.arff", "3:12", "duplicate attribute 'x' (first on line 2)"},
};

void check_rejected(const tools_test::RunResult& r, const std::string& expected_line) {
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == expected_line + "\n");  // exactly one line
  CHECK(r.out.empty());
}

}  // namespace

TEST_CASE("cli: every malformed demonstration is one located error, exit 2, nothing written", "[tools][cli]") {
  tools_test::Scratch s("cli-bad");
  for (const auto& b : BAD_INPUTS) {
    const std::string in = data(std::string("bad/") + b.file);
    CAPTURE(b.file);
    for (const char* ext : {".csv", ".arff"}) {
      const std::string fresh = s.path(std::string("fresh") + ext);
      check_rejected(run({"convert", "--in", in, "--out", fresh}), in + ":" + b.where + ": error: " + b.message);
      CHECK_FALSE(std::filesystem::exists(fresh));
      CHECK_FALSE(std::filesystem::exists(fresh + ".tmp"));
      const std::string old = s.path(std::string("old") + ext);
      tools_test::spit(old, "precious\n");
      run({"convert", "--in", in, "--out", old});
      CHECK(tools_test::slurp(old) == "precious\n");
      CHECK_FALSE(std::filesystem::exists(old + ".tmp"));
    }
  }
}

TEST_CASE("cli: a missing input file is a located error", "[tools][cli]") {
  tools_test::Scratch s("cli-missing");
  const std::string in = s.path("does-not-exist.csv");
  check_rejected(run({"convert", "--in", in, "--out", s.path("o.csv")}),
                 in + ":1:1: error: cannot open file: No such file or directory");
  CHECK_FALSE(std::filesystem::exists(s.path("o.csv")));
}

TEST_CASE("cli: a 1 GB line is rejected after 1 MiB, naming its line and column", "[tools][cli]") {
  tools_test::Scratch s("cli-huge");
  const std::string in = s.path("huge.csv");
  tools_test::spit(in, "# chatrl-demo v1 domain=toy features=1 actions=2\nx,action\n1,0\n");
  // Extend to 1 GiB with a hole: the fourth line is 1 GiB of NUL bytes and no newline (no disk is used).
  std::filesystem::resize_file(in, std::uintmax_t{1} << 30);
  check_rejected(run({"convert", "--in", in, "--out", s.path("o.csv")}),
                 in + ":4:1048577: error: line longer than 1048576 bytes");
  CHECK_FALSE(std::filesystem::exists(s.path("o.csv")));
}

TEST_CASE("cli: fit rejects what only a model meets: one class, values outside Q16.16", "[tools][cli]") {
  tools_test::Scratch s("cli-fit-bad");
  const std::string out = s.path("m.hpp");
  for (const char* model : {"tree", "gaussian", "mlp"}) {
    CAPTURE(model);
    const std::string single = data("bad/single_class.csv");
    check_rejected(run({"fit", "--model", model, "--in", single, "--out", out, "--name", "m"}),
                   single + ":3:1: error: a single class (action 0 on every row): a confidence model needs at least two");
    const std::string range = data("bad/out_of_q16_range.csv");
    check_rejected(run({"fit", "--model", model, "--in", range, "--out", out, "--name", "m"}),
                   range + ":4:1: error: value 40000 of feature 'x' is outside the Q16.16 range of the export "
                           "[-32768, 32767.99998]");
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("cli: bad options are one-line errors with exit 2", "[tools][cli]") {
  tools_test::Scratch s("cli-options");
  const std::string in = data("good/crlf.csv"), out = s.path("m.hpp");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "class"}),
                 "chat-train: error: --name 'class' is a C++ keyword");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "2x"}),
                 "chat-train: error: --name '2x' is not a C++ identifier (letters, digits, '_'; starting with a letter)");
  check_rejected(run({"fit", "--model", "forest", "--in", in, "--out", out, "--name", "m"}),
                 "chat-train: error: --model must be tree, gaussian or mlp, got 'forest'");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--name", "m"}),
                 "chat-train: error: missing required option '--out' (see --help)");
  // Another model's options, and empty values, are refused rather than ignored.
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "m", "--epochs", "5"}),
                 "chat-train: error: option '--epochs' applies to --model mlp, not tree");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "m", "--seed", "3"}),
                 "chat-train: error: option '--seed' applies to --model gaussian or mlp, not tree");
  check_rejected(run({"fit", "--model", "mlp", "--in", in, "--out", out, "--name", "m", "--covariance", "full"}),
                 "chat-train: error: option '--covariance' applies to --model gaussian, not mlp");
  check_rejected(run({"fit", "--model", "gaussian", "--in", in, "--out", out, "--name", "m", "--actions", ""}),
                 "chat-train: error: option '--actions' needs a value, got ''");
  check_rejected(run({"convert", "--in", in, "--out", ""}), "chat-train: error: option '--out' needs a value, got ''");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "m", "--checks", " 1"}),
                 "chat-train: error: option '--checks' needs an integer, got ' 1'");
  check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "m", "--threshold", " 0.5"}),
                 "chat-train: error: option '--threshold' needs a number, got ' 0.5'");
  check_rejected(run({"convert", "--in", in, "--out", out, "--bogus", "1"}),
                 "chat-train: error: unknown option '--bogus' (see --help)");
  check_rejected(run({"frobnicate"}), "chat-train: error: unknown command 'frobnicate' (commands: convert, fit, report, record, play)");
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("cli: fit names the model after --out's file name when --name is not given", "[tools][cli]") {
  tools_test::Scratch s("cli-fit-name");
  const std::string in = data("good/iris.arff");
  for (const auto& c : {std::pair<std::string, std::string>{"iris.hpp", "iris"}, {"keepaway-gphat.hpp", "keepaway_gphat"},
                        {"my model.v2.hpp", "my_model_v2"}, {"a--b", "a_b"}, {"Tree_1.h", "Tree_1"}}) {
    CAPTURE(c.first);
    const std::string out = s.path(c.first);
    const auto r = run({"fit", "--model", "tree", "--in", in, "--out", out});
    CHECK(r.status == 0);
    CHECK(r.err.empty());
    CHECK(r.out.rfind("tree " + c.second + ": ", 0) == 0);
    CHECK(tools_test::slurp(out).find("namespace chatrl::models::" + c.second + " {") != std::string::npos);
  }
  // A stem that is no name even so is an error that asks for --name; an explicit --name wins over the stem.
  for (const auto& c : {std::pair<std::string, std::string>{"3d.hpp", "'3d', is not a C++ identifier (letters, "
                                                                      "digits, '_'; starting with a letter)"},
                        {"class.hpp", "'class', is a C++ keyword"},
                        {"-x.hpp", "'_x', is not a C++ identifier (letters, digits, '_'; starting with a letter)"}}) {
    CAPTURE(c.first);
    const std::string out = s.path(c.first);
    check_rejected(run({"fit", "--model", "tree", "--in", in, "--out", out}),
                   "chat-train: error: no --name, and --out '" + out + "' does not give one: its stem as a name, " +
                       c.second + "; pass --name NAME");
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(run({"fit", "--model", "tree", "--in", in, "--out", out, "--name", "named"}).status == 0);
    CHECK(tools_test::slurp(out).find("namespace chatrl::models::named {") != std::string::npos);
  }
}

TEST_CASE("cli: every subcommand has --help", "[tools][cli]") {
  for (const char* cmd : {"convert", "fit", "report"}) {
    CAPTURE(cmd);
    const auto r = run({cmd, "--help"});
    CHECK(r.status == 0);
    CHECK(r.out.rfind(std::string("usage: chat-train ") + cmd, 0) == 0);
    CHECK(r.err.empty());
  }
  const auto r = run({"--help"});
  CHECK(r.status == 0);
  CHECK(r.out.find("commands:") != std::string::npos);
}

TEST_CASE("cli: a UTF-8 byte-order mark before the first line is skipped", "[tools][cli]") {
  tools_test::Scratch s("cli-bom");
  const std::string plain = data("good/crlf.csv"), bom = s.path("bom.csv");
  tools_test::spit(bom, "\xEF\xBB\xBF" + tools_test::slurp(plain));
  const auto a = run({"convert", "--in", plain, "--out", s.path("a.csv")});
  const auto b = run({"convert", "--in", bom, "--out", s.path("b.csv")});
  CHECK(a.status == 0);
  CHECK(b.status == 0);
  CHECK(tools_test::slurp(s.path("b.csv")) == tools_test::slurp(s.path("a.csv")));
}

TEST_CASE("cli: convert refuses a demonstration with no rows, as fit and report do", "[tools][cli]") {
  tools_test::Scratch s("cli-no-rows");
  const std::string in = s.path("head.csv"), out = s.path("out.csv");
  tools_test::spit(in, "# chatrl-demo v1 domain=x features=1 actions=2\nf,action\n");
  tools_test::spit(out, "precious\n");
  const auto r = run({"convert", "--in", in, "--out", out});
  CHECK(r.status == chat_train::EXIT_BAD_INPUT);
  CHECK(r.err == in + ":1:1: error: no demonstration rows to convert\n");
  CHECK(tools_test::slurp(out) == "precious\n");
}
