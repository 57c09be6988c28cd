# scoring: the paper's metrics, geodesics, aggregation and reports. Depends on core only; CGAL
# lives in internal/cgal_geodesics.cc alone (one expensive translation unit).
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
add_library(ihm_scoring
  pose_errors.cc
  spatial_index.cc
  triangle_contact.cc
  object_model.cc
  contact_error.cc
  trial_scorer.cc
  statistics.cc
  surface_distance.cc
  box_plot_svg.cc
  report.cc
  task_kind.cc
  internal/text_table.cc
  internal/cgal_geodesics.cc
)
add_library(ihm::scoring ALIAS ihm_scoring)
target_link_libraries(ihm_scoring
  PUBLIC ihm::core
  PRIVATE CGAL::CGAL CGAL::Eigen3_support ihm_warnings)
# CGAL's headers raise warnings of their own; keep ours clean without silencing them for our code.
# -fno-sanitize=bool: CGAL 5.5's Eigen_sparse_matrix::swap swaps a bool member it never
# initialised (Heat_method_3 calls it); UBSan would stop every heat-method test there.
set_source_files_properties(internal/cgal_geodesics.cc PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic;-fno-sanitize=bool")
