#pragma once
/// A results folder that appears complete or not at all. Everything is written into a hidden
/// staging folder beside the target (".NAME.tmp-XXXXXX"), which commit() renames onto the
/// target. An existing target is never touched unless `force`, and even then only if it is
/// empty or holds a manifest.json (it looks like an mbobs results folder): it is swapped
/// atomically with the new one and then removed. If anything fails before commit(), the
/// staging folder is removed and the target is as it was.
#include <filesystem>
#include <string>

namespace mbobs::runner {

class OutputFolder {
public:
  /// Checks the target and creates the staging folder (and missing parent folders) at once,
  /// so that a refused or unwritable target is reported before any work. InputError otherwise.
  OutputFolder(const std::string& target, bool force);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }
  /// Where to write; becomes target() at commit().
  const std::filesystem::path& staging() const { return staging_; }
  /// Writes `text` to staging()/relative (creating sub-folders); throws mbobs::Error on failure.
  void write(const std::string& relative, const std::string& text) const;
  void commit();

private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool force_;
  bool committed_ = false;
};

}  // namespace mbobs::runner
