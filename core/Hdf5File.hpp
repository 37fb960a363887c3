#pragma once
// A thin, checked wrapper of the HDF5 C API. Every call's return code is checked and a failure
// raises IoError naming the file and the object. Files opened for writing are written under a
// temporary name and renamed on commit(), so a crash never leaves a truncated file under the real name.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rubble
{
class Hdf5File
{
  public:
    enum class Mode
    {
        Read,
        WriteAtomic // write to "<path>.tmp.<pid>", rename to <path> on commit()
    };
    Hdf5File( const std::string& path, Mode mode );
    ~Hdf5File(); // an uncommitted atomic file is removed
    Hdf5File( const Hdf5File& ) = delete;
    Hdf5File& operator=( const Hdf5File& ) = delete;

    void commit(); // flush, close, rename into place
    const std::string& path() const { return _path; }

    void createGroup( const std::string& group );
    bool exists( const std::string& object ) const;

    template <class T>
    void writeDataset( const std::string& name, const T* data, const std::vector<std::uint64_t>& dims );
    template <class T>
    void writeDataset( const std::string& name, const std::vector<T>& data, const std::vector<std::uint64_t>& dims )
    {
        writeDataset( name, data.data(), dims );
    }
    void writeString( const std::string& name, const std::string& text );
    // A dataset written a block of rows at a time: create it with its whole shape, then write rows
    // [first, first + rows) of it (every column) from data, in any order.
    template <class T>
    void createDataset( const std::string& name, const std::vector<std::uint64_t>& dims );
    template <class T>
    void writeRows( const std::string& name, std::uint64_t first, std::uint64_t rows, const T* data );

    std::vector<std::uint64_t> datasetDims( const std::string& name ) const;
    std::string datasetType( const std::string& name ) const; // "float64", "uint64", "int32", "string", ...
    template <class T>
    std::vector<T> readDataset( const std::string& name, std::vector<std::uint64_t>* dims = nullptr ) const;
    std::string readString( const std::string& name ) const;

    template <class T>
    void writeAttribute( const std::string& object, const std::string& name, const T& value );
    void writeAttribute( const std::string& object, const std::string& name, const std::string& value );
    void writeAttribute( const std::string& object, const std::string& name, const char* value )
    {
        writeAttribute( object, name, std::string( value ) );
    }
    template <class T>
    T readAttribute( const std::string& object, const std::string& name ) const;
    std::string readStringAttribute( const std::string& object, const std::string& name ) const;
    bool hasAttribute( const std::string& object, const std::string& name ) const;
    std::vector<std::string> attributeNames( const std::string& object ) const;

    // Every group and dataset below "/", depth-first, as absolute paths ("/particles/position").
    std::vector<std::string> listObjects() const;
    bool isGroup( const std::string& object ) const;

  private:
    [[noreturn]] void fail( const std::string& what, const std::string& object ) const;
    hid_t createDatasetId( const std::string& name, hid_t type, const std::vector<std::uint64_t>& dims ); // open
    hid_t _file = -1;
    std::string _path, _tmp_path;
    Mode _mode;
    bool _committed = false;
};

// Writes text to path atomically (temporary name, then rename). Used for the XDMF sidecars.
void writeTextFileAtomic( const std::string& path, const std::string& text );
} // namespace rubble
