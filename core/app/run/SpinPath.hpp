#pragma once
// The prescribed spin period T(t) of a spin-up run (SPEC "Spin-up path"; the paper's Fig. 3 and
// Table 5):
//   t < t_start:                    T = T_start (settling)
//   t_start .. t_start + t_inter:   T linear from T_start to T_inter
//   then t_final, split into n_rest + 1 equal spin-up stages with n_rest rests of dt_rest between
//   them, T linear from T_inter to T_final over the stages (constant during rests);
//   after t_start + t_inter + t_final: hold at T_final.
// Or a user table of (t_s, T_h) rows, linear in T between rows and constant beyond the ends.
#include "core/Config.hpp"

#include <string>
#include <vector>

namespace rubble
{
class SpinPath
{
  public:
    struct ThreePhase
    {
        double T_start_h = 5.0, T_inter_h = 3.0, T_final_h = 2.26;
        double t_start_s = 700.0, t_inter_s = 7000.0, t_final_s = 320000.0;
        int n_rest = 5;
        double t_rest_s = 7000.0;
    };
    explicit SpinPath( const ThreePhase& p );
    // Rows of (t_s, T_h); t strictly increasing, T positive.
    SpinPath( std::vector<double> t_s, std::vector<double> T_h, const std::string& source );
    static SpinPath fromConfig( const Config& c );

    // From t_hold on, the period stays at T(t_hold) (a hold run branched from a spin-up; < 0: never).
    void holdFrom( double t_hold ) { _t_hold = t_hold; }
    double holdTime() const { return _t_hold; }

    double periodHours( double t ) const;
    double omega( double t ) const;                  // 2 pi / T, rad/s
    double endOfSpinUp() const { return _t.back(); } // time at which the hold begins, s
    // Stage boundaries (start of each segment), for plots and reports.
    const std::vector<double>& knotTimes() const { return _t; }
    const std::vector<double>& knotPeriods() const { return _T; }

  private:
    double rawPeriodHours( double t ) const;
    std::vector<double> _t, _T; // piecewise-linear knots
    double _t_hold = -1.0;
};
} // namespace rubble
