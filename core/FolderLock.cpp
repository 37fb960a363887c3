#include "FolderLock.hpp"

#include "Error.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace rubble
{
FolderLock::FolderLock( const std::string& folder, const std::string& what )
{
    std::error_code ec;
    std::filesystem::create_directories( folder, ec );
    if ( ec )
        throw IoError( "cannot create output folder '" + folder + "': " + ec.message() +
                       " (give a writable place: output.dir, or --dir for a study)" );
    const std::string path = ( std::filesystem::path( folder ) / ".rubble.lock" ).string();
    _fd = ::open( path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644 );
    if ( _fd < 0 )
        throw IoError( "cannot open the lock file '" + path + "': " + std::strerror( errno ) );
    if ( ::flock( _fd, LOCK_EX | LOCK_NB ) != 0 )
    {
        const int err = errno;
        std::ifstream in( path );
        std::string holder;
        std::getline( in, holder );
        ::close( _fd );
        _fd = -1;
        if ( err == EWOULDBLOCK )
            throw InputError( "output folder '" + folder + "' is in use by another rubble process (" +
                              ( holder.empty() ? std::string( "unknown" ) : holder ) +
                              "): wait for it to finish, or stop it; one writer per folder" );
        throw IoError( "cannot lock '" + path + "': " + std::strerror( err ) );
    }
    std::ostringstream os;
    os << what << ", pid " << ::getpid() << "\n";
    const std::string text = os.str();
    if ( ::ftruncate( _fd, 0 ) == 0 )
    {
        const ssize_t written = ::pwrite( _fd, text.data(), text.size(), 0 );
        (void)written; // the text is only for the message of a second process
    }
}

FolderLock::~FolderLock()
{
    if ( _fd >= 0 )
        ::close( _fd ); // releases the lock
}
} // namespace rubble
