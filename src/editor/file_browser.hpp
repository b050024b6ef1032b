#pragma once
// The in-app file browser (Dear ImGui + std::filesystem): folders and files
// filtered by extension, a path field, the recent files, Enter to confirm,
// Escape to cancel. One modal at a time; the caller says what it is for.
#include <optional>
#include <string>
#include <vector>

#include "editor/config.hpp"

namespace cd::editor {

enum class FilePurpose { OpenMesh, OpenCage, ExportObj, ExportWeights, Screenshot, OpenSession, SaveSession,
                         ExportSequence, ExportPosedControl, OpenPose, OpenParentCage, OpenLocalCage };

class FileBrowser {
 public:
  // Opens the browser on folder with the file name preset (save dialogs).
  void show(std::string title, FilePurpose purpose, bool save, const std::string& folder,
            const std::string& default_name, std::vector<std::string> extensions);
  // Draws the modal; returns the chosen path once, when confirmed.
  std::optional<std::string> draw(const Config& config);
  FilePurpose purpose() const { return purpose_; }
  bool visible() const { return visible_; }

 private:
  void refresh();
  bool matches(const std::string& name) const;

  bool visible_ = false, pending_open_ = false, save_ = false, focus_name_ = false;
  FilePurpose purpose_ = FilePurpose::OpenMesh;
  std::string title_, folder_, error_;
  char name_[1024] = {};
  std::vector<std::string> extensions_;
  std::vector<std::string> dirs_, files_;
  int selected_ = -1;
};

}  // namespace cd::editor
