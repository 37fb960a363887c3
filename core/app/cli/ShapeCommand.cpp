#include "ShapeCommand.hpp"
#include "Subcommand.hpp"

#include "analysis/DidymosModel.hpp"
#include "analysis/ShapeIO.hpp"
#include "analysis/SurfaceSlopes.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace rubble
{
void runShapeCommand( const ShapeCommandOptions& o, std::ostream& os )
{
    TriangleMesh mesh;
    std::vector<std::string> notes;
    Vec3 file_extent;
    if ( o.file.empty() )
    {
        mesh = makeDidymosLike();
        notes.push_back( "no file given: the embedded Didymos-like shape" );
    }
    else
    {
        ShapeReadResult r = readShapeModel( o.file, o.units, o.facets );
        mesh = std::move( r.mesh );
        notes = std::move( r.notes );
    }
    file_extent = meshExtents( mesh );
    const MassProperties before = computeMassProperties( mesh );
    const MassProperties mp = centreAndAlign( mesh );
    const Vec3 e = meshExtents( mesh );
    const double mass = o.density * mp.volume;
    const double r_eq = 0.5 * mp.equivalentDiameter();
    char buf[400];
    os << "shape model   " << mesh.source << "\n";
    for ( const auto& n : notes )
        os << "  note        " << n << "\n";
    std::snprintf( buf, sizeof buf,
                   "mesh          %zu vertices, %zu facets (closed, outward)\n"
                   "volume        %.6g km^3   surface %.6g km^2\n"
                   "D_eq          %.2f m (volume-equivalent diameter)\n"
                   "extents       %.1f x %.1f x %.1f m in the file's frame\n"
                   "              %.1f x %.1f x %.1f m along the principal axes (a, b, c; spin axis z)\n"
                   "centroid      (%.3f, %.3f, %.3f) m in the file's frame (moved to the origin)\n",
                   mesh.vertices.size(), mesh.facets.size(), mp.volume / 1e9, surfaceArea( mesh ) / 1e6,
                   mp.equivalentDiameter(), file_extent.x, file_extent.y, file_extent.z, e.x, e.y, e.z,
                   before.centroid.x, before.centroid.y, before.centroid.z );
    os << buf;
    std::snprintf( buf, sizeof buf,
                   "moments       %.5g, %.5g, %.5g kg m^2 at %.4g kg/m^3 (M = %.4g kg)\n"
                   "              I / (M R_eq^2) = %.4f, %.4f, %.4f (uniform sphere: 0.4)\n",
                   o.density * mp.moments[0], o.density * mp.moments[1], o.density * mp.moments[2], o.density, mass,
                   mp.moments[0] / ( mp.volume * r_eq * r_eq ), mp.moments[1] / ( mp.volume * r_eq * r_eq ),
                   mp.moments[2] / ( mp.volume * r_eq * r_eq ) );
    os << buf;
    const auto t0 = std::chrono::steady_clock::now();
    SlopeOptions so;
    so.sample_facets = o.sample_facets;
    so.progress_interval_s = 5.0;
    const std::size_t nf = mesh.facets.size();
    if ( nf > 20000 && ( o.sample_facets == 0 || o.sample_facets > 20000 ) )
        std::fprintf( stderr,
                      "rubble shape: the exact slopes of %zu facets cost %.3g facet-pair evaluations (~%.0f s at "
                      "~10 M per second and core); --sample-facets 5000 gives the statistics in a fraction\n",
                      nf, double( nf ) * double( nf ), double( nf ) * double( nf ) / 1e7 );
    const SlopeMap s = computeSlopes( mesh, o.density, o.period_h, so );
    const double secs = std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count();
    if ( s.evaluated < nf )
    {
        std::snprintf( buf, sizeof buf,
                       "  note        slopes at %zu of the %zu facets (every %zu-th: --sample-facets)\n", s.evaluated,
                       nf, nf / s.evaluated );
        os << buf;
    }
    std::snprintf( buf, sizeof buf,
                   "slopes        at T = %.4g h, rho_B = %.4g kg/m^3 (exact polyhedron gravity + centrifugal; %.2f s)\n"
                   "              mean %.2f deg, median %.2f, 90%% %.2f, max %.2f (area-weighted)\n"
                   "              area above 30 deg: %.2f%%, above 45: %.2f%%, above 90: %.2f%%\n",
                   o.period_h, o.density, secs, s.mean_deg, s.median_deg, s.p90_deg, s.max_deg,
                   100 * s.area_fraction_above_30, 100 * s.area_fraction_above_45, 100 * s.area_fraction_above_90 );
    os << buf;
    const auto h = slopeHistogram( s, 10.0 );
    os << "histogram     (area fraction per 10 deg)\n";
    for ( std::size_t k = 0; k < h.size(); ++k )
        if ( h[k] > 0 )
        {
            std::snprintf( buf, sizeof buf, "  %3zu-%3zu deg %6.2f%% ", 10 * k, 10 * k + 10, 100 * h[k] );
            os << buf << std::string( static_cast<std::size_t>( std::lround( 60 * h[k] ) ), '#' ) << "\n";
        }
    if ( !o.output.empty() )
    {
        Hdf5File f( o.output, Hdf5File::Mode::WriteAtomic );
        f.writeAttribute( "/", "format", "rubble" );
        f.writeAttribute( "/", "file_kind", "slopes" );
        f.writeAttribute( "/", "source", mesh.source );
        f.writeAttribute( "/", "period_h", o.period_h );
        f.writeAttribute( "/", "bulk_density_kg_m3", o.density );
        std::vector<double> c;
        for ( const auto& x : s.centroid )
            c.insert( c.end(), { x.x, x.y, x.z } );
        writeShapeGroup( f, "/shape", mesh );
        f.createGroup( "/slopes" );
        f.writeDataset( "/slopes/slope_deg", s.slope_deg, { s.slope_deg.size() } );
        f.writeDataset( "/slopes/g_eff_m_s2", s.g_eff_m_s2, { s.g_eff_m_s2.size() } );
        f.writeDataset( "/slopes/area_m2", s.area_m2, { s.area_m2.size() } );
        f.writeDataset( "/slopes/centroid_m", c, { s.centroid.size(), 3 } );
        f.commit();
        os << "slope map     " << o.output << "   (scripts/plot-slopes.py " << o.output << ")\n";
    }
    if ( !o.export_obj.empty() )
    {
        writeObj( o.export_obj, mesh, mesh.source + ", centred and aligned by rubble shape" );
        os << "mesh written  " << o.export_obj << "\n";
    }
}

Subcommand addShapeCommand( CLI::App& app )
{
    auto o = std::make_shared<ShapeCommandOptions>();
    auto* shape = app.add_subcommand( "shape", "Shape-model volume, D_eq, extents, moments and surface slopes" );
    shape->add_option( "file", o->file, "Shape model (.obj, or vertex .csv); omit for the embedded Didymos-like" )
        ->check( CLI::ExistingFile );
    shape->add_option( "--facets", o->facets, "Facet CSV of a vertex/facet pair (default: found beside it)" );
    shape->add_option( "--units", o->units, "Length unit of the file: m, km, auto" )
        ->check( CLI::IsMember( { "m", "km", "auto" } ) )
        ->capture_default_str();
    shape->add_option( "--period-h", o->period_h, "Spin period for the slopes, h (0 = no spin)" )
        ->check( finiteIn( 1e-3, 1e6, true ) )
        ->capture_default_str();
    shape->add_option( "--density", o->density, "Bulk density for the slopes, kg/m^3" )
        ->check( finiteIn( 1.0, 1e5, false ) )
        ->capture_default_str();
    shape->add_option( "--sample-facets", o->sample_facets,
                       "Evaluate the slopes at about this many facets, evenly spread (0 = all; the exact field is "
                       "O(F) per facet: a 1M-facet model at 5000 facets takes minutes instead of days)" );
    shape->add_option( "--output,-o", o->output, "Write the per-facet slope map (HDF5)" );
    shape->add_option( "--export-obj", o->export_obj, "Write the centred, aligned mesh as OBJ (m)" );
    return { shape, true,
             [o]
             {
                 runShapeCommand( *o, std::cout );
                 return 0;
             } };
}
} // namespace rubble
