// Atomic output files (docs/design.md "Files"): write to a temporary name in the same folder, fsync, rename
// over the final name. An interrupted or failed write never leaves a file under the final name.
#pragma once
#include <filesystem>
#include <string>

namespace diskgrav {

class AtomicOutput {
 public:
  // Throws InputError if the final name's folder does not exist or is not writable.
  explicit AtomicOutput(std::filesystem::path final_path);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  // Removes the temporary file unless commit() succeeded.
  ~AtomicOutput();

  // Where to write: ".NAME.tmp.PID" beside the final file.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  // fsync the temporary file, rename it over the final name, fsync the folder.
  void commit();

 private:
  std::filesystem::path final_, temp_;
  bool committed_ = false;
};

// Writes text to PATH atomically.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace diskgrav
