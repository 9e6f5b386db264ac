#pragma once
// The exit codes of the debrisflow command line (listed in `debrisflow --help` and the README).
namespace debrisflow::exit_code {

inline constexpr int kOk = 0;
inline constexpr int kError = 2;         // bad input (the message names the file and the key) or an I/O failure
inline constexpr int kRunFailed = 3;     // an unstable run (last good state written), or a matrix group that failed
inline constexpr int kWriteFailed = 4;   // an output could not be written (disk full, quota, a missing or read-only folder): no partial file under a final name
inline constexpr int kUsage = 64;        // a command-line usage error (unknown option or subcommand, bad value)
inline constexpr int kInterrupted = 130; // stopped by Ctrl-C / SIGTERM with a checkpoint: run again with --resume

/// The text of --help's footer.
inline constexpr const char* kHelpText =
    "Exit codes: 0 success; 2 bad input or I/O error (the message names the file and key); 3 unstable run or "
    "failed matrix group; 4 an output could not be written (the message says why: disk full: free space and run the same "
    "command again, with --resume for a run; a missing or read-only folder; no partial file is left under a final name); 64 command-line usage error; 130 interrupted (resumable: run again with --resume, or "
    "the same matrix command).";

}  // namespace debrisflow::exit_code
