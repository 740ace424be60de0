#include "coupling/liggghts_screen.hpp"

#include <sys/types.h>

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace coupling {

namespace {

struct Stream {
  LiggghtsScreen screen;
  std::string line;  // the part of the current line written so far
  bool reported = false;
};

bool is_error(const std::string& line) { return line.rfind("ERROR", 0) == 0; }

// The last non-empty line of the log (LIGGGHTS writes the error to the screen first).
std::string last_logged_command(const std::string& log_name) {
  std::ifstream log(log_name);
  std::string line, last;
  while (std::getline(log, line))
    if (!line.empty() && !is_error(line)) last = line;
  return last;
}

void report(Stream& stream) {
  std::cerr << "cfddem: LIGGGHTS: " << stream.line << "\n";
  if (stream.reported) return;
  stream.reported = true;
  if (stream.screen.log != nullptr && *stream.screen.log != nullptr)
    std::fflush(*stream.screen.log);
  if (!stream.screen.log_name.empty()) {
    const std::string command = last_logged_command(stream.screen.log_name);
    if (!command.empty())
      std::cerr << "cfddem: LIGGGHTS: its log's line before the error: " << command << "\n";
  }
  if (stream.screen.file != nullptr)
    std::cerr << "cfddem: (LIGGGHTS output is in " << stream.screen.file_name << ")\n";
  std::cerr.flush();
  if (stream.screen.on_error) stream.screen.on_error(stream.line);
}

ssize_t write(void* cookie, const char* data, size_t size) {
  auto& stream = *static_cast<Stream*>(cookie);
  if (stream.screen.file != nullptr) {
    std::fwrite(data, 1, size, stream.screen.file);
    std::fflush(stream.screen.file);
  }
  for (size_t k = 0; k < size; ++k) {
    if (data[k] != '\n') {
      stream.line += data[k];
      continue;
    }
    if (is_error(stream.line)) report(stream);
    stream.line.clear();
  }
  return static_cast<ssize_t>(size);
}

int close(void* cookie) {
  auto* stream = static_cast<Stream*>(cookie);
  const int result = stream->screen.file != nullptr ? std::fclose(stream->screen.file) : 0;
  delete stream;
  return result;
}

}  // namespace

std::FILE* open_liggghts_screen(LiggghtsScreen screen) {
  auto* stream = new Stream{std::move(screen), {}, false};
  std::FILE* file = fopencookie(stream, "w", {nullptr, write, nullptr, close});
  if (file == nullptr) {
    delete stream;
    throw std::runtime_error("cannot open a stream for LIGGGHTS' screen");
  }
  std::setvbuf(file, nullptr, _IOLBF, 0);  // each line reaches write() when it ends
  return file;
}

}  // namespace coupling
