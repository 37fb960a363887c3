#include "ShapeModel.hpp"

#include "MeshIntegrity.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace rubble
{
namespace
{
std::string facetText( const TriangleMesh& m, std::size_t f )
{
    std::ostringstream os;
    os << "facet " << f + 1 << " (vertices " << m.facets[f][0] + 1 << ", " << m.facets[f][1] + 1 << ", "
       << m.facets[f][2] + 1 << ", 1-based)";
    return os.str();
}

double signedVolume( const TriangleMesh& m )
{
    double v = 0;
    for ( const auto& f : m.facets )
        v += dot( m.vertices[f[0]], cross( m.vertices[f[1]], m.vertices[f[2]] ) ) / 6.0;
    return v;
}
} // namespace

double MassProperties::equivalentDiameter() const { return std::cbrt( 6.0 * volume / units::pi ); }

void validateMesh( TriangleMesh& mesh, std::vector<std::string>& notes )
{
    const std::string& src = mesh.source;
    if ( mesh.facets.size() < 4 || mesh.vertices.size() < 4 )
        throw InputError( "shape model '" + src + "': " + std::to_string( mesh.vertices.size() ) + " vertices and " +
                          std::to_string( mesh.facets.size() ) +
                          " facets; a closed triangle mesh needs at least 4 of each" );
    const int nv = static_cast<int>( mesh.vertices.size() );
    for ( std::size_t f = 0; f < mesh.facets.size(); ++f )
        for ( int k = 0; k < 3; ++k )
            if ( mesh.facets[f][k] < 0 || mesh.facets[f][k] >= nv )
                throw InputError( "shape model '" + src + "': " + facetText( mesh, f ) +
                                  " refers to a vertex that does not exist; accepted: 1.." + std::to_string( nv ) );

    // Drop unreferenced vertices (safe: they bound nothing).
    std::vector<int> remap( nv, -1 );
    for ( const auto& f : mesh.facets )
        for ( int k = 0; k < 3; ++k )
            remap[f[k]] = 0;
    int kept = 0;
    for ( int v = 0; v < nv; ++v )
        if ( remap[v] == 0 )
            remap[v] = kept++;
    if ( kept < nv )
    {
        std::vector<Vec3> vs( kept );
        for ( int v = 0; v < nv; ++v )
            if ( remap[v] >= 0 )
                vs[remap[v]] = mesh.vertices[v];
        mesh.vertices.swap( vs );
        for ( auto& f : mesh.facets )
            for ( int k = 0; k < 3; ++k )
                f[k] = remap[f[k]];
        notes.push_back( "dropped " + std::to_string( nv - kept ) + " unreferenced vertices" );
    }

    // Degenerate facets: repeated vertex or (relative) zero area.
    const Vec3 ext = meshExtents( mesh );
    const double scale = std::max( { ext.x, ext.y, ext.z } );
    for ( std::size_t f = 0; f < mesh.facets.size(); ++f )
    {
        const auto& t = mesh.facets[f];
        const double area2 =
            norm( cross( mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]] ) );
        if ( t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !( area2 > 1e-14 * scale * scale ) )
            throw InputError( "shape model '" + src + "': " + facetText( mesh, f ) +
                              " is degenerate (zero area); accepted: triangles with three distinct, non-collinear "
                              "vertices" );
    }

    // Closed and consistently wound: every directed edge exactly once, and its reverse exactly once.
    std::map<std::pair<int, int>, std::size_t> directed;
    for ( std::size_t f = 0; f < mesh.facets.size(); ++f )
        for ( int k = 0; k < 3; ++k )
        {
            const int a = mesh.facets[f][k], b = mesh.facets[f][( k + 1 ) % 3];
            auto [it, fresh] = directed.emplace( std::make_pair( a, b ), f );
            if ( !fresh )
                throw InputError( "shape model '" + src +
                                  "': inconsistent winding or non-manifold edge: " + facetText( mesh, it->second ) +
                                  " and " + facetText( mesh, f ) + " both run along the edge " +
                                  std::to_string( a + 1 ) + " -> " + std::to_string( b + 1 ) +
                                  "; accepted: a closed surface whose facets all turn the same way" );
        }
    for ( const auto& [e, f] : directed )
        if ( !directed.count( { e.second, e.first } ) )
            throw InputError( "shape model '" + src + "': the mesh is open: the edge " + std::to_string( e.first + 1 ) +
                              " - " + std::to_string( e.second + 1 ) + " of " + facetText( mesh, f ) +
                              " has no neighbouring facet; accepted: a closed (watertight) surface" );

    // One simple surface: not two closed bodies side by side or overlapping (whose volumes would be
    // counted twice), not a surface that passes through itself.
    int components = 0;
    const std::vector<int> component = meshComponents( mesh, components );
    if ( components > 1 )
    {
        const std::size_t second =
            std::find_if( component.begin(), component.end(), []( int c ) { return c != 0; } ) - component.begin();
        throw InputError( "shape model '" + src + "': the mesh is " + std::to_string( components ) +
                          " separate closed surfaces (" + facetText( mesh, 0 ) + " and " + facetText( mesh, second ) +
                          " are on different ones); accepted: one closed surface (the bodies of a binary go in "
                          "separate files)" );
    }
    const auto [f1, f2] = firstCrossingFacets( mesh );
    if ( f1 >= 0 )
        throw InputError( "shape model '" + src + "': the surface intersects itself: " + facetText( mesh, f1 ) +
                          " crosses " + facetText( mesh, f2 ) +
                          "; accepted: a surface that does not pass through "
                          "itself" );

    const double v = signedVolume( mesh );
    if ( v < 0 )
    {
        for ( auto& f : mesh.facets )
            std::swap( f[1], f[2] );
        notes.push_back( "facets were wound inward (clockwise from outside); flipped all of them" );
    }
    else if ( v == 0 )
        throw InputError( "shape model '" + src + "': the enclosed volume is zero" );
}

MassProperties computeMassProperties( const TriangleMesh& mesh )
{
    // Tetrahedra (0, a, b, c): volume V = a.(b x c)/6; first moment V (a+b+c)/4; second moments
    // int x_i x_j dV = V/20 (sum_k a_i a_j ... + (a+b+c)_i (a+b+c)_j) (the canonical covariance).
    MassProperties mp;
    double vol = 0;
    Vec3 first;
    double second[3][3] = {};
    for ( const auto& f : mesh.facets )
    {
        const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
        const double v = dot( a, cross( b, c ) ) / 6.0;
        vol += v;
        const Vec3 s = a + b + c;
        first += v / 4.0 * s;
        for ( int i = 0; i < 3; ++i )
            for ( int j = 0; j < 3; ++j )
                second[i][j] += v / 20.0 * ( a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j] );
    }
    mp.volume = vol;
    mp.centroid = ( 1.0 / vol ) * first;
    // Shift the second moments to the centroid, then I = tr(S) 1 - S.
    double s[3][3];
    for ( int i = 0; i < 3; ++i )
        for ( int j = 0; j < 3; ++j )
            s[i][j] = second[i][j] - vol * mp.centroid[i] * mp.centroid[j];
    const double tr = s[0][0] + s[1][1] + s[2][2];
    Eigen::Matrix3d inertia;
    for ( int i = 0; i < 3; ++i )
        for ( int j = 0; j < 3; ++j )
        {
            mp.inertia[i][j] = ( i == j ? tr : 0.0 ) - s[i][j];
            inertia( i, j ) = mp.inertia[i][j];
        }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig( inertia );
    Eigen::Matrix3d axes = eig.eigenvectors(); // ascending eigenvalues
    if ( axes.determinant() < 0 )
        axes.col( 0 ) = -axes.col( 0 );
    for ( int k = 0; k < 3; ++k )
    {
        mp.moments[k] = eig.eigenvalues()( k );
        mp.axes[k] = Vec3( axes( 0, k ), axes( 1, k ), axes( 2, k ) );
    }
    return mp;
}

MassProperties centreAndAlign( TriangleMesh& mesh )
{
    const MassProperties mp = computeMassProperties( mesh );
    for ( auto& v : mesh.vertices )
    {
        const Vec3 d = v - mp.centroid;
        v = Vec3( dot( d, mp.axes[0] ), dot( d, mp.axes[1] ), dot( d, mp.axes[2] ) );
    }
    return computeMassProperties( mesh );
}

Vec3 meshExtents( const TriangleMesh& mesh )
{
    Vec3 lo( INFINITY, INFINITY, INFINITY ), hi( -INFINITY, -INFINITY, -INFINITY );
    for ( const auto& v : mesh.vertices )
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = std::min( lo[d], v[d] );
            hi[d] = std::max( hi[d], v[d] );
        }
    return hi - lo;
}

double circumscribedRadius( const TriangleMesh& mesh )
{
    double r2 = 0;
    for ( const auto& v : mesh.vertices )
        r2 = std::max( r2, norm2( v ) );
    return std::sqrt( r2 );
}

double surfaceArea( const TriangleMesh& mesh )
{
    double a = 0;
    for ( const auto& f : mesh.facets )
        a +=
            0.5 * norm( cross( mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]] ) );
    return a;
}
} // namespace rubble
