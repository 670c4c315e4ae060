// SPDX-License-Identifier: MIT
// cli.hpp: the chat-train command line as a function, so tests drive it in-process with their own streams:
// run({"convert", "--in", F, "--out", G}, out, err) returns the exit status (0 ok, 2 bad input, 1 internal).
// Errors are one line on err; outputs are written through OUT.tmp and a rename. Host-only.
#pragma once

#include "args.hpp"
#include "fit_cmd.hpp"
#include "play_cmd.hpp"
#include "record_cmd.hpp"
#include "report_cmd.hpp"

#include "chatrl/train/demo.hpp"
#include "chatrl/train/error.hpp"

#include <exception>
#include <ostream>
#include <string>
#include <vector>

namespace chat_train {

inline const std::vector<OptionSpec>& convert_options() {
  static const std::vector<OptionSpec> o = {
      {"in", false, "input demonstration (.csv chatrl-demo v1, or .arff)"},
      {"out", false, "output file; .arff writes ARFF, anything else CSV"},
  };
  return o;
}

inline int cmd_convert(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, convert_options());
  if (args.help()) {
    out << usage_text("chat-train convert --in F --out G",
                      "Converts a demonstration between chatrl-demo v1 CSV and Weka ARFF (by file extension).",
                      convert_options());
    return 0;
  }
  const std::string in = args.required("in");
  const Demo d = read_demo(in);
  if (d.rows() == 0) throw Error(in, 1, 1, "no demonstration rows to convert");
  write_demo(d, args.required("out"));
  return 0;
}

inline std::string main_usage() {
  return "usage: chat-train <command> [options]   (chat-train <command> --help for its options)\n"
         "commands:\n"
         "  convert   convert a demonstration between CSV (chatrl-demo v1) and ARFF\n"
         "  fit       fit a confidence model (tree, gaussian, mlp) and export it as a C++ header\n"
         "  report    print the paper's Table 2 columns for a demonstration\n"
         "  record    record a demonstration from a scripted or learned demonstrator\n"
         "  play      record a demonstration played by a human in the terminal\n";
}

/// The whole tool. argv excludes the program name.
inline int run(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  try {
    if (argv.empty()) {
      err << main_usage();
      return EXIT_BAD_INPUT;
    }
    const std::string cmd = argv[0];
    const std::vector<std::string> rest(argv.begin() + 1, argv.end());
    if (cmd == "--help" || cmd == "help") {
      out << main_usage();
      return 0;
    }
    if (cmd == "convert") return cmd_convert(rest, out);
    if (cmd == "fit") return cmd_fit(rest, out, err);
    if (cmd == "report") return cmd_report(rest, out, err);
    if (cmd == "record") return cmd_record(rest, out, err);
    if (cmd == "play") return cmd_play(rest, out, err);
    throw Error("unknown command '" + cmd + "' (commands: convert, fit, report, record, play)");
  } catch (const Error& e) {
    err << e.what() << "\n";
    return EXIT_BAD_INPUT;
  } catch (const std::exception& e) {
    err << "chat-train: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace chat_train
