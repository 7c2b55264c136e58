#include "tools/run/staged_folder.h"

#include <unistd.h>

#include <stdexcept>
#include <system_error>

#include "core/error.h"
#include "core/text_file.h"
#include "tools/run/variant_run.h"

namespace skidvio {

namespace fs = std::filesystem;

namespace {

/// `target` with a suffix naming what it is and this process (two imports
/// into one folder at once must not share a staging folder).
fs::path sibling(const fs::path& target, const std::string& what) {
  return target.parent_path() / (target.filename().string() + "." + what + "-" + std::to_string(::getpid()));
}

[[noreturn]] void fail(const std::string& what, const fs::path& path, const std::error_code& ec) {
  throw std::runtime_error(path.string() + ": cannot " + what + ": " + ec.message());
}

}  // namespace

StagedFolder::StagedFolder(const fs::path& dir, const std::string& incomplete_note) {
  std::error_code ec;
  target_ = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) fail("resolve the folder", dir, ec);
  if (target_.filename().empty()) target_ = target_.parent_path();  // "out/"
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw InputError(dir.string(), "exists and is not a folder");
  staging_ = sibling(target_, "partial");
  fs::remove_all(staging_, ec);  // left by a dead process that had this pid
  if (ec) fail("remove the stale folder", staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) fail("create the folder", staging_, ec);
  writeTextFile(staging_ / kIncompleteMarker, incomplete_note);
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // best effort: a destructor does not throw
}

void StagedFolder::commit() {
  std::error_code ec;
  fs::remove(staging_ / kIncompleteMarker, ec);
  if (ec) fail("remove " + std::string(kIncompleteMarker), staging_, ec);
  const bool replacing = fs::exists(target_, ec);
  const fs::path aside = sibling(target_, "replaced");
  if (replacing) {
    fs::remove_all(aside, ec);
    fs::rename(target_, aside, ec);
    if (ec) fail("move the earlier folder aside to " + aside.string(), target_, ec);
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code restore;
    if (replacing) fs::rename(aside, target_, restore);
    fail("rename " + staging_.string() + " to it", target_, ec);
  }
  committed_ = true;
  if (replacing) {
    fs::remove_all(aside, ec);
    if (ec) fail("remove the earlier folder", aside, ec);
  }
}

}  // namespace skidvio
