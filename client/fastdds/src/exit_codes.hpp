#pragma once
/// @file
/// What graspd-fastdds-client's exit status means (the same for every subcommand).

namespace graspd::fastdds {

enum ExitCode : int {
  kExitOk = 0,        ///< graspd answered with status ok
  kExitFailed = 1,    ///< graspd answered with an error status (message on stderr)
  kExitBadInput = 2,  ///< bad arguments or input files, or a DDS configuration Fast DDS refused
  kExitTimeout = 3,   ///< no graspd matched, or no answer, within --timeout
};

/// 128 + the signal, as a shell reports a process that a signal stopped.
inline int interrupted_exit_code(int signo) { return 128 + signo; }

}  // namespace graspd::fastdds
