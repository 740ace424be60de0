// Errors that may arise on some ranks only (a file opened by rank 0, a directory it creates).
#pragma once

#include <mpi.h>

#include <climits>
#include <exception>
#include <stdexcept>
#include <string>

namespace cfd {

/// Runs `action` on every rank of `comm`; if it throws on any rank, throws Error (constructed from
/// a message) on every rank with the message of the lowest failing rank. So every rank takes the
/// same error path, and none waits in a collective for a rank that has stopped.
template <class Error = std::runtime_error, class Action>
void run_collectively(MPI_Comm comm, Action&& action) {
  std::string message;
  try {
    action();
  } catch (const std::exception& error) {
    message = error.what();
    if (message.empty()) message = "unknown error";
  }
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  int failing = message.empty() ? INT_MAX : rank;
  MPI_Allreduce(MPI_IN_PLACE, &failing, 1, MPI_INT, MPI_MIN, comm);
  if (failing == INT_MAX) return;
  int length = static_cast<int>(message.size());
  MPI_Bcast(&length, 1, MPI_INT, failing, comm);
  message.resize(static_cast<size_t>(length));
  MPI_Bcast(message.data(), length, MPI_CHAR, failing, comm);
  throw Error(message);
}

}  // namespace cfd
