# Elevation mapping parameters (loaded by perceptive::loadMappingConfig). SI units unless the key names
# one. Sec. numbers refer to Jenelten et al., RA-L 2020.

# Robot-centric grid, Sec. IV-B: 1.6 m x 1.6 m with 0.035 m square cells.
grid:
  length_x_m: 1.6
  length_y_m: 1.6
  resolution_m: 0.035
  center_ahead_m: 0.3   # map centre ahead of the base (the camera sees from ~0.8 m ahead): -0.5 .. +1.1 m

# Depth camera (front, pitched down 30 deg; Sec. VI: point clouds at 6 Hz).
# Height noise sigma_z(d) = sigma_const_m + sigma_quad_per_m * (d - quad_offset_m)^2,
# lateral noise sigma_xy(d) = sigma_lateral * d (structured-light model of the paper's ref. [10]).
sensor:
  min_range_m: 0.3
  max_range_m: 3.0
  update_rate_hz: 6.0
  sigma_const_m: 0.0012
  sigma_quad_per_m: 0.0019
  quad_offset_m: 0.4
  sigma_lateral: 0.0014
  foot_rejection_radius_m: 0.1   # Sec. III: reject points on the feet
  body_margin_m: 0.03            # and points within this of a leg link's capsule (thighs, shanks)

# Per-cell height variance.
variance:
  min_m2: 1.0e-6
  max_m2: 0.01
  process_noise_m2_per_s: 1.0e-4
  mahalanobis_threshold: 2.5

# Sec. III: height drift compensation against the latest scan.
drift_compensation:
  enabled: true
  gain: 1.0          # the whole map takes the full median offset: consistent with the latest scan
                     # (0.2 left cells out of view 80 % of the drift behind, issue #15)
  min_cells: 50       # fewer cells known in both scan and map: no estimate (a scan that sees little of the map)
  max_offset_m: 0.1   # a larger median offset is an outlier, not drift: not applied

# Visibility cleanup: a cell standing more than clearance_m above a ray that passed through it is cleared
# (moved or removed obstacles; the paper's loose bricks). Every ray_stride-th point casts a ray; the
# skip_cells cells next to the point's own are not checked (grazing rays near the surface).
visibility_cleanup:
  enabled: true     # off: a moved obstacle stays until its cells expire
  clearance_m: 0.03
  ray_stride: 8
  skip_cells: 2
  upper_bound: true   # unknown cells under a ray: in-painting capped at the ray's height + margin
  upper_bound_margin_m: 0.01

# Edge sharpening (Sec. III) of the in-painted cells: where the smoothed layer bends (|Laplacian| above the
# threshold: an edge, not a plane or a slope), in-painted cells near the bend take the min of their 7 x 7
# neighbourhood: an occlusion shadow lies behind an edge and below the grazing ray, so the unseen cells
# are the lower level (in-painting alone extends a step-down's top over the void). Measured cells are
# never changed.
edge_sharpening:
  enabled: true     # off: in-painted ramps across occluded edges stay ramps
  laplacian_threshold_m: 0.005   # 4-neighbour Laplacian of the smoothed layer [m]
  blur_sigma_cells: 1.0
  window_radius_cells: 3         # strips up to ~6 cells wide

# Surface normals (layers normal_x/y/z: the directions of the WBC's friction cones at the feet).
# slope_limited: per axis the minmod of the one-sided differences (Sobel-weighted over 3 rows): exact on
# planes, and a cell next to a step edge keeps its own level's normal. Off: the plain 3x3 Sobel gradient,
# which tilts both sides of an edge by atan(step / 2 r) (68 deg at a 0.17 m step). Slope and score
# (eq. (5)) use Sobel either way.
normals:
  slope_limited: true
