#include "coupling/liggghts_screen.hpp"

#include <sys/types.h>

#include <iostream>
#include <stdexcept>

namespace coupling {

namespace {

bool is_error(const std::string& line) { return line.rfind("ERROR", 0) == 0; }

// LIGGGHTS' Error::warning writes "WARNING: <text> (<source file>:<line>)".
constexpr const char* kWarningPrefix = "WARNING: ";
bool is_warning(const std::string& line) { return line.rfind(kWarningPrefix, 0) == 0; }

// A line-buffered stdio stream passing its bytes on to `file` (if any) and handing each
// complete line to `on_line`.
struct LineStream {
  std::FILE* file = nullptr;
  std::function<void(const std::string& line)> on_line;
  std::function<void()> on_close;
  std::string line;  // the part of the current line written so far
};

ssize_t write(void* cookie, const char* data, size_t size) {
  auto& stream = *static_cast<LineStream*>(cookie);
  if (stream.file != nullptr) {
    std::fwrite(data, 1, size, stream.file);
    std::fflush(stream.file);  // an MPI_Abort may follow
  }
  for (size_t k = 0; k < size; ++k) {
    if (data[k] != '\n') {
      stream.line += data[k];
      continue;
    }
    stream.on_line(stream.line);
    stream.line.clear();
  }
  return static_cast<ssize_t>(size);
}

int close(void* cookie) {
  auto* stream = static_cast<LineStream*>(cookie);
  const int result = stream->file != nullptr ? std::fclose(stream->file) : 0;
  if (stream->on_close) stream->on_close();
  delete stream;
  return result;
}

std::FILE* open_line_stream(LineStream* stream) {
  std::FILE* file = fopencookie(stream, "w", {nullptr, write, nullptr, close});
  if (file == nullptr) {
    delete stream;
    throw std::runtime_error("cannot open a stream for LIGGGHTS' output");
  }
  std::setvbuf(file, nullptr, _IOLBF, 0);  // each line reaches write() when it ends
  return file;
}

}  // namespace

bool is_echoed_command(const std::string& line) {
  return !line.empty() && line[0] >= 'a' && line[0] <= 'z';
}

std::FILE* open_liggghts_screen(LiggghtsScreen screen) {
  auto* stream = new LineStream{screen.file, nullptr, nullptr, {}};
  auto reported = std::make_shared<bool>(false);
  stream->on_line = [screen = std::move(screen), reported](const std::string& line) {
    if (is_warning(line) && screen.on_warning) {
      try {
        screen.on_warning(line.substr(std::string(kWarningPrefix).size()));
      } catch (...) {  // this runs inside LIGGGHTS' fprintf, a C library call
      }
    }
    if (!is_error(line)) return;
    std::cerr << "cfddem: LIGGGHTS: " << line << "\n";
    if (*reported) return;
    *reported = true;
    if (screen.log && screen.log->open) {
      const LiggghtsLogTail& log = *screen.log;
      if (!log.last_command.empty()) {
        std::cerr << "cfddem: LIGGGHTS: its command before the error: " << log.last_command;
        // An error in a `run` of cfddem's own names what the script set up, not the run.
        if (!log.script_read.empty())
          std::cerr << " (cfddem's own, after the script '" << log.script_read << "': the "
                    << (log.last_command.rfind("run 0 ", 0) == 0 ? "set-up of the first run"
                                                                 : "coupled run's DEM steps")
                    << ")";
        std::cerr << "\n";
      }
      if (!log.last_line.empty() && log.last_line != log.last_command)
        std::cerr << "cfddem: LIGGGHTS: its log's last line: " << log.last_line << "\n";
    }
    if (screen.file != nullptr)
      std::cerr << "cfddem: (LIGGGHTS output is in " << screen.file_name << ")\n";
    std::cerr.flush();
    if (screen.on_error) screen.on_error(line);
  };
  return open_line_stream(stream);
}

std::FILE* open_liggghts_log(std::FILE* file, const std::shared_ptr<LiggghtsLogTail>& tail) {
  auto* stream = new LineStream{file, nullptr, nullptr, {}};
  stream->on_line = [tail](const std::string& line) {
    if (line.empty() || is_error(line)) return;
    tail->last_line = line;
    if (is_echoed_command(line)) tail->last_command = line;
  };
  stream->on_close = [tail] { tail->open = false; };
  return open_line_stream(stream);
}

}  // namespace coupling
