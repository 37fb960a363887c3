#pragma once
// Readers and a writer for shape models.
//  - Wavefront OBJ: "v x y z" and "f i j k" lines (1-based; "i/t/n" forms and negative indices
//    accepted; polygons fanned into triangles); other records ignored.
//  - The vertex/facet CSV pair of ../shared/data/shapes/ (e.g. Didymos_A_vert_met.csv with
//    Didymos_A_facet.csv): vertex rows "0,x,y,z", facet rows "i,j,k,," with 1-based indices.
//    Given the vertex file, the facet file is found beside it ("<prefix>_vert*.csv" ->
//    "<prefix>_facet*.csv") unless named explicitly.
// Units: "m", "km" or "auto" (auto: km when the largest extent is below 100, as for the OBJ
// models of small bodies given in km; the choice is reported in the notes).
#include "ShapeModel.hpp"

#include <string>
#include <vector>

namespace rubble
{
struct ShapeReadResult
{
    TriangleMesh mesh;              // validated, in metres, as read (not yet centred)
    std::vector<std::string> notes; // unit choice and repairs, for the log
};

ShapeReadResult readShapeModel( const std::string& path, const std::string& units = "auto",
                                const std::string& facet_file = "" );

// A mesh stored in an HDF5 file: <group>/vertices (float64 V x 3, m), <group>/facets (int32 F x 3,
// 0-based). Used by pile files (/shape) and slope maps.
class Hdf5File;
void writeShapeGroup( Hdf5File& f, const std::string& group, const TriangleMesh& mesh );
TriangleMesh readShapeGroup( const std::string& file, const std::string& group );

// Writes an OBJ (metres) atomically.
void writeObj( const std::string& path, const TriangleMesh& mesh, const std::string& comment );
} // namespace rubble
