#pragma once
// What the paper itself reported (Cruciani et al., RA-L 2020), for reports to show beside a
// simulation's own tables. Its Table II is four methods on a real Allegro hand over its Level I
// tasks (500 trials each); its Table III is the DMG planner's planned paths for an ABB YuMi on
// four Level III tasks. Neither is this testbed's robot or a simulation.
#include <string_view>

namespace ihm::scoring {

struct PaperTableIIRow {
  std::string_view method;
  double drops_pct, err_pos_cm, err_pos_pct, err_or_pct;
};
inline constexpr PaperTableIIRow kPaperTableII[] = {
    {"point-contact", 5, 1.69, 36.81, 9.74},
    {"relaxed-position", 9, 1.64, 30.95, 10.43},
    {"relaxed-position-orientation", 7, 1.54, 29.19, 9.84},
    {"relaxed-rigidity", 0, 1.32, 28.67, 9.86},
};

// One object's column of Table III, by the YCB id of its task.
struct PaperTableIIIColumn {
  std::string_view object_id;
  double err_pos_cm, err_pos_pct, err_or_pct, g_euc_cm, g_geo_cm, g_min_cm, dmg_s, plan_s;
};
inline constexpr PaperTableIIIColumn kPaperTableIII[] = {
    {"009_gelatin_box", 0.505, 9.9, 0.016, 1.125, 1.127, 0.013, 10.312, 0.023},
    {"003_cracker_box", 0.267, 2.7, 0.044, 0.862, 0.862, 0.057, 15.467, 0.004},
    {"033_spatula", 0.513, 8.8, 0.023, 0.746, 1.505, 0.034, 13.406, 6.7e-05},
    {"010_potted_meat_can", 0.610, 11.0, 0.049, 0.663, 0.663, 0.004, 18.295, 0.002},
};

}  // namespace ihm::scoring
