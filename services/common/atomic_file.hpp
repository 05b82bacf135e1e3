#pragma once
/// Writing a file so that no reader and no crash ever sees half of it: the bytes go to a temporary
/// file beside the target (AtomicTempPath: same folder, so the rename stays on one file system),
/// the temporary is fsynced, renamed over the target, and the folder is fsynced so that the rename
/// itself survives a power cut. A reader sees the old file or the new one, never a mix. On failure
/// the temporary is removed and the target is as it was. One writer per path at a time (two
/// writers of one path share the temporary's name). Thread-compatible.

#include <filesystem>
#include <functional>
#include <string_view>

namespace swarmtwin {

/// The temporary file the writers below use for path: "<folder>/.<file name>.tmp" (hidden, so
/// that a crash leaves nothing that a listing of "*.ckpt" or "*.json" would pick up).
std::filesystem::path AtomicTempPath(const std::filesystem::path& path);

/// Writes bytes to path atomically and durably (see the top of this file).
/// @throws swarmtwin::Error (kInternal) "WriteFileAtomically(<path>): <call>(<file>) failed:
/// <errno text>" when open, write, fsync, close or rename fails (e.g. "No space left on device").
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// As above, for a writer that opens its output by name (a library's file writer):
/// write_temp(temp) creates and writes the file temp; this then fsyncs it, renames it over path and
/// fsyncs the folder. If write_temp throws, the temporary is removed and its exception propagates.
/// @throws swarmtwin::Error (kInternal) as above for the fsync and the rename.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temp)>& write_temp);

}  // namespace swarmtwin
