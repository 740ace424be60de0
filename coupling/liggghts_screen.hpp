#pragma once
// LIGGGHTS' screen stream, replaced by one that reports its errors at once.
//
// LIGGGHTS reports a script error by printing "ERROR..." to its screen and then calling exit()
// (an error every rank sees) or MPI_Abort (an error of one rank). MPI_Abort runs no exit handler
// and leaves buffered files unwritten, and ranks other than 0 have no screen at all, so the user
// would see nothing but Open MPI's banner. The replacement passes everything on to the screen
// file (rank 0, line by line) and, on every rank, copies each ERROR line to stderr as it is
// written, with the line of LIGGGHTS' log (which echoes the commands) just before it: many of
// LIGGGHTS' messages do not name the command, e.g. "Label wasn't found" after a `jump`.

#include <cstdio>
#include <functional>
#include <string>

namespace coupling {

struct LiggghtsScreen {
  std::FILE* file = nullptr;  // LIGGGHTS' screen file (rank 0), or nullptr
  std::string file_name, log_name;
  std::FILE* const* log = nullptr;  // where LIGGGHTS keeps its log stream (flushed before reading)
  // Called once, with the first ERROR line, before LIGGGHTS stops the process.
  std::function<void(const std::string& error)> on_error;
};

/// A stream that LIGGGHTS can use as its screen (it closes it at the end, which closes
/// `screen.file`).
std::FILE* open_liggghts_screen(LiggghtsScreen screen);

}  // namespace coupling
