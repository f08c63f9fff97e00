#pragma once
// For a build without OpenCV: the camera commands still exist, take any arguments and say how
// to get a build that has them.
#include <string>

#include <CLI/CLI.hpp>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cli {

inline void add_command_needing_opencv(CLI::App& app, const std::string& name,
                                       const std::string& description) {
  CLI::App* command = app.add_subcommand(name, description + " (needs OpenCV)");
  command->allow_extras();
  set_action(*command, [name] {
    fail(
        "`gdrag {}` needs OpenCV, which this build of gdrag was made without: install it "
        "(sudo apt-get install libopencv-dev), then configure and build again "
        "(cmake --preset release && cmake --build --preset release)",
        name);
  });
}

}  // namespace gdrag::cli
