#pragma once
// The store's exception, apart from the store so that the SQLite wrapper
// (scheduler/sqlite_db.h) below it can throw it.

#include <stdexcept>

namespace rheo {

// Store failures that are not a refusal: the file cannot be opened, SQLite
// reports an error, an argument is malformed (an unknown sweep, ...). The
// message is one line.
struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace rheo
