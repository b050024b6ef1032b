#pragma once
// The autosave clock's period, shared by saving and opening sessions.
namespace cd::editor {

// Seconds between autosaves: $CAGEDEFORM_AUTOSAVE_SECONDS (tests), else 30.
double autosave_interval();

}  // namespace cd::editor
