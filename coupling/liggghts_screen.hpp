#pragma once
// LIGGGHTS' screen and log streams, replaced by ones that report its errors at once.
//
// LIGGGHTS reports a script error by printing "ERROR..." to its screen and then calling exit()
// (an error every rank sees) or MPI_Abort (an error of one rank). MPI_Abort runs no exit handler
// and leaves buffered files unwritten, and ranks other than 0 have no screen at all, so the user
// would see nothing but Open MPI's banner. The replacement screen passes everything on to the
// screen file (rank 0, line by line) and, on every rank, hands each WARNING line to the owner
// (LIGGGHTS' warnings, the gas fixes' among them, would otherwise reach only the screen file) and
// copies each ERROR line to stderr as it is written, with the last command the log echoed before it
// (the log echoes each command before LIGGGHTS runs it: many of LIGGGHTS' messages do not name the
// command, e.g. "Label wasn't found" after a `jump`), and the log's last line if that is the
// command's own output. The log is followed only while it is the stream given here: after a `log`
// command in the script the command before an error is not known.

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace coupling {

/// What the log stream has written last, for the screen stream's report.
struct LiggghtsLogTail {
  std::string last_line;     // the last complete non-empty line
  std::string last_command;  // the last line that is an echoed command (see is_echoed_command)
  bool open = true;          // false once LIGGGHTS has closed the stream (`log` command, end)
  // The script, once LIGGGHTS has read all of it: the commands after it are cfddem's own runs.
  std::string script_read;
};

struct LiggghtsScreen {
  std::FILE* file = nullptr;  // LIGGGHTS' screen file (rank 0), or nullptr
  std::string file_name;
  std::shared_ptr<const LiggghtsLogTail> log;  // rank 0's log, or nullptr
  // Called once, with the first ERROR line, before LIGGGHTS stops the process (from inside its
  // fprintf: it must not throw).
  std::function<void(const std::string& error)> on_error;
  // Called with each WARNING line, without its "WARNING: " (from inside LIGGGHTS' fprintf;
  // what it throws is dropped).
  std::function<void(const std::string& warning)> on_warning;
};

/// Whether a log line is a command LIGGGHTS echoed: command names are lower-case words, while
/// its output lines start with a capital ("Created 136 atoms", "WARNING: ..."), a digit or a blank.
bool is_echoed_command(const std::string& line);

/// A stream for LIGGGHTS' screen. LIGGGHTS does not close its screen: the owner closes it with
/// std::fclose (which closes `screen.file`) after deleting the LAMMPS instance.
std::FILE* open_liggghts_screen(LiggghtsScreen screen);

/// A stream for LIGGGHTS' log that passes everything on to `file` and keeps its last line in
/// `tail`. LIGGGHTS closes it (which closes `file`).
std::FILE* open_liggghts_log(std::FILE* file, const std::shared_ptr<LiggghtsLogTail>& tail);

}  // namespace coupling
