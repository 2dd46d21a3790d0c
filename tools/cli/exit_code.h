#pragma once
/// \file exit_code.h
/// The process exit codes of the `ezlift` command (documented in the README and docs): the
/// command line's vocabulary. The libraries report through exceptions (InputError,
/// meshes::MeshError) and results; the run functions and main.cpp map them to these codes.

namespace ezlift::cli {

/// Process exit codes of the `ezlift` command.
enum ExitCode : int {
  kExitOk = 0,           ///< success (`plan`: solved)
  kExitInternal = 1,     ///< internal error (a bug; please report)
  kExitBadInput = 2,     ///< bad input or usage error
  kExitNoSolution = 3,   ///< `plan`: no solution within the budget
  kExitDisagreement = 4,  ///< `compare`: the mesh missed a collision the analytic check found
  kExitInvalidPath = 5,   ///< `verify`: the path fails verification
  kExitMissingDependency = 6  ///< `figures`, `plan --figure`: python3/matplotlib/numpy missing; `view`, `plan --view`: three.js or the viewer missing
};

}  // namespace ezlift::cli
