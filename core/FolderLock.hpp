#pragma once
// One writer per output folder (issue 15 item 7): an advisory lock (flock) on <folder>/.rubble.lock,
// held for the life of the object, i.e. of a run or a study. The kernel releases it when the
// process dies, so a lock left by a killed process is never stale; the file keeps the holder's pid
// and command for the message. A second rubble process on the same folder stops with an InputError
// that names the folder and the holder.
#include <string>

namespace rubble
{
class FolderLock
{
  public:
    // Creates the folder if needed; `what` names the holder in messages ("run", "study").
    FolderLock( const std::string& folder, const std::string& what );
    ~FolderLock();
    FolderLock( const FolderLock& ) = delete;
    FolderLock& operator=( const FolderLock& ) = delete;

  private:
    int _fd = -1;
};
} // namespace rubble
