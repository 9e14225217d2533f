#pragma once
// Where a program finds its data files at run time, with no path compiled in.
//
//   Installed (cmake --install, prefix P): P/bin/<program> and P/share/vsgrasp/ with
//     models/ (the source tree's models and the ones the build makes), servo.yaml, procman.cfg.
//   Build tree: <build>/bin/<program> (the tests: <build>/tests/) and
//     <build>/vsgrasp-data-paths.txt, written at configure time (cmake/install.cmake): lines
//     NAME=PATH for the source tree's models folder ("models"), the folder of the models the
//     build makes ("generated_models") and every data file (servo.yaml, procman.cfg).
//
// $VSGRASP_MODELS, when set and not empty, names the models folder in both (procman.cfg passes
// the same variable to the processes' command lines).
#include <string>

namespace vsgrasp {

// The folder of the running program (/proc/self/exe); "" if it cannot be read.
std::string executable_dir();

// The models folder: $VSGRASP_MODELS; else <exe>/../share/vsgrasp/models if it is a folder
// (installed); else the build tree's "models". If none is found, the installed location, so
// that the error of the file that then fails to open names where it was looked for.
std::string models_dir();

// A model file the build makes (box_keypoints.bin): models_dir()/name if that file exists, else
// <exe>/../share/vsgrasp/models/name if that exists (installed), else the build tree's
// "generated_models"/name (whether made yet or not), else models_dir()/name.
std::string generated_model_file(const std::string& name);

// A data file kept beside the models (servo.yaml, procman.cfg): <exe>/../share/vsgrasp/name if
// it exists (installed); else the build tree's entry for name; else the installed location.
std::string data_file(const std::string& name);

}  // namespace vsgrasp
