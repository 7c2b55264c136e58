#pragma once
/// An output folder written whole or not at all (issue 22): the files go into
/// a fresh sibling `<dir>.partial-<pid>/`, marked INCOMPLETE while they are
/// written, and commit() puts it in place of `dir`, so an earlier folder
/// there is replaced entirely (no file of an earlier import survives beside
/// the new ones). Without commit(), e.g. when the writer throws, the sibling
/// is removed and `dir` is left as it was; only a process that dies leaves
/// the sibling, with INCOMPLETE in it. Used by `import-bag`.
#include <filesystem>
#include <string>

namespace skidvio {

class StagedFolder {
 public:
  /// Creates the staging folder beside `dir` (beside the folder a link `dir`
  /// points to: renames work within one file system) with an INCOMPLETE file
  /// holding `incomplete_note`. Throws InputError when `dir` exists and is
  /// not a folder, std::runtime_error naming the folder when it cannot be made.
  StagedFolder(const std::filesystem::path& dir, const std::string& incomplete_note);
  /// Removes the staging folder unless committed.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where to write until commit().
  const std::filesystem::path& path() const { return staging_; }
  /// Removes INCOMPLETE and renames the staging folder to `dir`; an earlier
  /// `dir` is moved aside first and removed after. std::runtime_error naming
  /// the folders on failure (the earlier `dir` is then put back).
  void commit();

 private:
  std::filesystem::path target_;   ///< dir, links resolved
  std::filesystem::path staging_;  ///< target_ + ".partial-<pid>"
  bool committed_ = false;
};

}  // namespace skidvio
