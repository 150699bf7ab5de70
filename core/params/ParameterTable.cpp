#include "params/ParameterTable.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/AtomicFile.h"

namespace lasergrasp::core {

namespace {

constexpr int kSchemaVersion = 1;

ParameterSpec boolParam(std::string key, bool def, std::string doc) {
    return {std::move(key), ParameterType::Bool, def, "", 0, 1, std::move(doc), {}};
}
ParameterSpec intParam(std::string key, int def, std::string unit, int lo, int hi,
                       std::string doc) {
    return {std::move(key), ParameterType::Int, def, std::move(unit), double(lo),
            double(hi),     std::move(doc),     {}};
}
ParameterSpec doubleParam(std::string key, double def, std::string unit, double lo, double hi,
                          std::string doc) {
    return {
        std::move(key), ParameterType::Double, def, std::move(unit), lo, hi, std::move(doc), {}};
}
ParameterSpec textParam(std::string key, std::string def, std::string doc) {
    return {std::move(key), ParameterType::Text, std::move(def), "", 0, 0, std::move(doc), {}};
}
ParameterSpec choiceParam(std::string key, std::string def, std::vector<std::string> choices,
                          std::string doc) {
    return {std::move(key), ParameterType::Choice, std::move(def), "", 0, 0,
            std::move(doc), std::move(choices)};
}

std::vector<ParameterSpec> makeTable() {
    return {
        // Simulated source
        doubleParam("sim.fps", 30.0, "Hz", 1.0, 120.0,
                    "Frame rate of the simulated camera when paced in real time"),
        intParam("sim.seed", 1, "", 0, 1000000000, "Seed of every random draw of the simulation"),
        // Simulated depth sensor (structured light, Xtion-like)
        boolParam("sim.noise.enabled", true, "Add the structured-light depth noise model"),
        doubleParam("sim.noise.sigma_z0_mm", 0.93, "mm", 0.0, 20.0,
                    "Axial depth noise: constant term of sigma(z) = a + b z^2"),
        doubleParam("sim.noise.sigma_z2_mm", 1.07, "mm/m^2", 0.0, 20.0,
                    "Axial depth noise: quadratic term b of sigma(z) = a + b z^2"),
        doubleParam("sim.noise.quantization_mm", 1.0, "mm", 0.0, 10.0,
                    "Depth quantisation step (the Xtion reports whole millimetres); 0 = off"),
        doubleParam("sim.noise.edge_jump_m", 0.02, "m", 0.001, 1.0,
                    "Depth jump between neighbours that marks an object edge"),
        intParam("sim.noise.edge_invalid_px", 1, "px", 0, 10,
                 "Pixels invalidated on the far side of a depth edge"),
        doubleParam("sim.noise.oblique_deg", 75.0, "deg", 0.0, 90.0,
                    "Incidence angle beyond which depth pixels start to drop out"),
        doubleParam("sim.noise.oblique_dropout", 0.3, "", 0.0, 1.0,
                    "Depth dropout probability at grazing incidence (ramps up from oblique_deg)"),
        doubleParam("sim.depth.min_m", 0.45, "m", 0.1, 2.0, "Nearest valid depth"),
        doubleParam("sim.depth.max_m", 3.5, "m", 0.5, 10.0, "Farthest valid depth"),
        doubleParam("sim.color.noise_sigma", 2.0, "levels", 0.0, 50.0,
                    "Gaussian noise on the 8-bit colour image"),
        // Simulated laser pointer
        boolParam("sim.laser.enabled", true, "The laser pointer is switched on"),
        doubleParam("sim.laser.tremor_deg", 0.12, "deg", 0.0, 5.0,
                    "Hand tremor: standard deviation of the pointing direction"),
        doubleParam("sim.laser.spot_radius_mm", 1.5, "mm", 0.1, 20.0,
                    "Radius of the laser spot at the pointer's aperture"),
        doubleParam("sim.laser.divergence_mrad", 1.0, "mrad", 0.0, 20.0,
                    "Beam divergence: the spot radius grows by this per metre travelled"),
        doubleParam("sim.laser.power", 1.0, "", 0.0, 4.0,
                    "Brightness of the spot relative to a typical 5 mW red pointer"),
        intParam("sim.laser.script_sweep_frames", 20, "frames", 0, 1000,
                 "Scripted laser path: frames spent sweeping across the table to the next object"),
        intParam("sim.laser.script_dwell_frames", 45, "frames", 1, 10000,
                 "Scripted laser path: frames resting on each object"),
        intParam("sim.laser.script_off_frames", 15, "frames", 0, 1000,
                 "Scripted laser path: frames switched off after about one dwell in three"),
        // Image pre-processing (paper section 2.1)
        boolParam("vision.preprocess.median_enabled", true,
                  "Median filter against salt-and-pepper noise before detection"),
        intParam("vision.preprocess.median_kernel", 3, "px", 1, 9,
                 "Median filter aperture (odd; even values are rounded up)"),
        boolParam("vision.preprocess.saturation_enabled", true,
                  "Lift the saturation of weakly reflective pixels (HSV)"),
        intParam("vision.preprocess.weak_saturation_max", 40, "", 1, 255,
                 "Pixels with 0 < S < this (OpenCV 8-bit HSV) count as weakly reflective"),
        intParam("vision.preprocess.saturation_boost", 50, "", 0, 255,
                 "Added to S of weakly reflective pixels"),
        // CNN detector (YOLO family on OpenCV DNN)
        boolParam("vision.cnn.enabled", true,
                  "Run the CNN detector (without it, object boxes come from depth proposals)"),
        textParam("vision.cnn.model_config", "resources/models/yolo-fastest-1.1-coco.json",
                  "Model description (JSON: files, input size, thresholds, class map)"),
        doubleParam("vision.cnn.score_threshold", 0.0, "", 0.0, 1.0,
                    "Minimum CNN box score; 0 = the model config's value"),
        doubleParam("vision.cnn.nms_threshold", 0.0, "IoU", 0.0, 1.0,
                    "CNN boxes of one class overlapping more are merged; 0 = the model config's"),
        intParam("vision.cnn.input_size", 0, "px", 0, 2048,
                 "Square CNN input side, a multiple of 32; 0 = the model config's value"),
        // Detection stage composition
        choiceParam("vision.objects.source", "depth", {"depth", "cnn"},
                    "Object boxes for the lock: depth proposals, or the CNN (depth if it fails)"),
        choiceParam("vision.laser.input", "raw", {"raw", "preprocessed"},
                    "Image the laser detector looks at"),
        // Classical laser-dot detector (vision/LaserDetector)
        choiceParam("vision.laser.color", "red", {"red", "green", "blue"},
                    "Colour of the pointer: the channel its halo lifts"),
        intParam("vision.laser.min_core_contrast", 25, "levels", 1, 255,
                 "The dot's white core is brighter than its surroundings by at least this"),
        intParam("vision.laser.min_core_level", 245, "levels", 0, 255,
                 "Darkest colour channel at the core's centre at least this (a clipped white)"),
        doubleParam("vision.laser.min_core_radius_px", 0.8, "px", 0.0, 50.0,
                    "Smallest half-contrast radius of the dot's core"),
        doubleParam("vision.laser.max_core_radius_px", 3.0, "px", 0.5, 50.0,
                    "Largest half-contrast radius of the core (larger white spots: highlights)"),
        intParam("vision.laser.bright_surround_level", 200, "levels", 0, 255,
                 "Surround this bright (steel, white): core contrast and size gates relaxed"),
        doubleParam("vision.laser.bright_max_core_radius_px", 5.0, "px", 0.5, 50.0,
                    "Largest half-contrast core radius on such a bright surround"),
        doubleParam("vision.laser.window_scale_px", 2.6, "px", 0.5, 50.0,
                    "Size of the detector's windows (top-hat, rays, surround) in core radii"),
        doubleParam("vision.laser.min_roundness", 0.6, "", 0.0, 1.0,
                    "Share of 16 rays whose core edge lies near the median core radius"),
        textParam("vision.laser.weights", "resources/models/laser-classic-weights.json",
                  "The classical detector's fitted score weights, with their provenance (JSON)"),
        doubleParam("vision.laser.min_confidence", 0.5, "", 0.0, 1.0,
                    "The best candidate is the dot when its confidence reaches this"),
        intParam("vision.laser.max_candidates", 400, "", 1, 10000,
                 "Bright spots examined per frame (highest contrast first)"),
        doubleParam("vision.laser.box_half_px", 3.0, "px", 0.0, 50.0,
                    "Half side of the laser box the lock tests: the dot's own size (0: the "
                    "measured core + 1 px, which grows on steel)"),
        boolParam("vision.laser.prior_enabled", true,
                  "Favour candidates near the last detection (temporal consistency)"),
        doubleParam("vision.laser.prior_radius_px", 10.0, "px", 0.0, 200.0,
                    "Temporal prior: how far the dot may move between two frames"),
        doubleParam("vision.laser.prior_bonus", 1.5, "log-odds", 0.0, 10.0,
                    "Temporal prior: score added to a candidate near the last detection"),
        intParam("vision.laser.prior_frames", 3, "frames", 1, 1000,
                 "Temporal prior: dropped after this many frames without a detection"),
        // The static scene the dot adds light to (vision/AddedLight)
        boolParam("vision.laser.change.enabled", true,
                  "Learn the static scene and look for the light the dot adds to it"),
        doubleParam("vision.laser.change.rise_rate", 0.05, "", 0.0, 1.0,
                    "Share of a brightening the learnt scene takes on per frame"),
        doubleParam("vision.laser.change.fall_rate", 0.5, "", 0.0, 1.0,
                    "Share of a darkening the learnt scene takes on per frame"),
        intParam("vision.laser.change.guard_px", 12, "px", 0, 200,
                 "No brightening is learnt this close to the detected dot"),
        intParam("vision.laser.change.ready_frames", 4, "frames", 0, 1000,
                 "Steady frames before the learnt scene is trusted"),
        intParam("vision.laser.change.changed_level", 40, "levels", 1, 765,
                 "Added light (B + G + R) that counts a pixel as changed"),
        doubleParam("vision.laser.change.max_changed_share", 0.01, "", 0.0, 1.0,
                    "More changed pixels than this share: the scene moved, learn it again"),
        intParam("vision.laser.change.clipped_level", 235, "levels", 1, 255,
                 "A channel this bright may be clipped under the camera's noise: left out when "
                 "a dot is centred on its added light"),
        doubleParam("vision.laser.change.min_added", 40.0, "levels", 0.0, 765.0,
                    "A candidate adding less light (B + G + R) to the scene is a highlight"),
        doubleParam("vision.laser.change.dot_added", 45.0, "levels", 0.0, 765.0,
                    "Added light (B + G + R) that makes a dot when no candidate passes"),
        doubleParam("vision.laser.change.max_area_px", 150.0, "px", 1.0, 100000.0,
                    "Added-light blobs larger than this are not the dot"),
        // Lock (paper section 2.2, with hysteresis)
        intParam("vision.lock.dwell_frames", 3, "frames", 1, 60,
                 "Consecutive frames with the laser inside an object's box before it locks"),
        intParam("vision.lock.release_frames", 5, "frames", 1, 120,
                 "Consecutive frames without the laser on the locked object before it unlocks"),
        doubleParam("vision.lock.margin_px", 2.0, "px", 0.0, 50.0,
                    "The laser box may stick out of the object box by this much"),
        doubleParam("vision.lock.hold_margin_px", 2.0, "px", 0.0, 50.0,
                    "The locked object keeps the laser within this much more margin"),
        doubleParam("vision.lock.same_object_iou", 0.3, "", 0.0, 1.0,
                    "Boxes of one kind overlapping at least this much are the same object"),
        // Tabletop segmentation (paper section 3.1)
        intParam("cloud.stride", 2, "px", 1, 8,
                 "Keep every n-th depth pixel in each direction for segmentation"),
        doubleParam("cloud.pass.z_min_m", 0.3, "m", 0.0, 5.0, "Pass-through: nearest depth kept"),
        doubleParam("cloud.pass.z_max_m", 1.6, "m", 0.1, 10.0, "Pass-through: farthest depth kept"),
        doubleParam("cloud.pass.x_max_m", 1.0, "m", 0.05, 10.0,
                    "Pass-through: keep points with |x| below this (camera frame)"),
        doubleParam("cloud.pass.y_max_m", 1.0, "m", 0.05, 10.0,
                    "Pass-through: keep points with |y| below this (camera frame)"),
        doubleParam("cloud.voxel_leaf_m", 0.005, "m", 0.001, 0.05, "Voxel grid leaf size"),
        doubleParam("cloud.plane.distance_m", 0.008, "m", 0.001, 0.05,
                    "RANSAC: points closer than this to the plane are table"),
        intParam("cloud.plane.max_iterations", 200, "", 10, 10000, "RANSAC iterations"),
        doubleParam("cloud.plane.min_inlier_share", 0.2, "", 0.0, 1.0,
                    "A plane must hold at least this share of the points to be the table"),
        doubleParam("cloud.object.min_height_m", 0.005, "m", 0.0, 0.1,
                    "Points at least this high above the table belong to objects"),
        doubleParam("cloud.object.max_height_m", 0.35, "m", 0.02, 2.0,
                    "Points higher than this above the table are ignored"),
        boolParam("cloud.object.grow_enabled", true,
                  "Grow object boxes over flat parts near the table (fork handles)"),
        doubleParam("cloud.object.grow_height_m", 0.0018, "m", 0.0, 0.05,
                    "Box growth: lowest smoothed height still counted as object"),
        intParam("cloud.box.band_px", 4, "px", 0, 32,
                 "Object boxes from full-resolution pixels within this band of the cluster's "
                 "box (0: the voxel cluster's box)"),
        doubleParam("cloud.box.min_height_m", 0.0035, "m", 0.0, 0.05,
                    "Full-resolution box: lowest height above the table of an object pixel"),
        intParam("cloud.box.colour_px", 2, "px", 0, 8,
                 "Full-resolution box: pixels a side may grow where only colour tells the "
                 "object from the table it stands on (0: off)"),
        doubleParam("cloud.box.colour_contrast", 0.03, "", 0.0, 1.8,
                    "Full-resolution box: least distance in linear RGB between object and table "
                    "(lit or in shadow) for the colour step"),
        doubleParam("cloud.box.shadow_brightness", 0.3, "", 0.0, 1.0,
                    "Full-resolution box: darkest shadow on the table, as a share of its "
                    "brightness a few pixels away"),
        doubleParam("cloud.cluster.tolerance_m", 0.015, "m", 0.002, 0.2,
                    "Euclidean clustering: neighbour distance"),
        intParam("cloud.cluster.min_points", 25, "", 1, 100000, "Smallest cluster kept"),
        intParam("cloud.cluster.max_points", 40000, "", 10, 1000000, "Largest cluster kept"),
        doubleParam("cloud.determination.threshold", 0.06, "", 0.001, 1.0,
                    "Eq. (1): largest normalised distance from locked box centre to centroid"),
        boolParam("cloud.split.enabled", true,
                  "Split clusters at concave edges (LCCP): objects touching or stacked"),
        intParam(
            "cloud.split.min_cluster_points", 1000, "", 0, 1000000,
            "Concave split: only clusters this large (larger than one small household object)"),
        doubleParam("cloud.split.seed_m", 0.03, "m", 0.005, 0.2,
                    "Concave split: supervoxel seed spacing"),
        doubleParam("cloud.split.concavity_deg", 10.0, "deg", 0.0, 90.0,
                    "Concave split: edges more concave than this separate parts"),
        intParam("cloud.split.min_segment_supervoxels", 15, "", 0, 1000,
                 "Concave split: smaller parts merge back into a neighbour (handles)"),
        boolParam("cloud.outlier.enabled", true, "Statistical outlier removal on each cluster"),
        intParam("cloud.outlier.mean_k", 16, "", 2, 200, "Outlier removal: neighbours considered"),
        doubleParam("cloud.outlier.stddev", 1.5, "sigma", 0.1, 10.0,
                    "Outlier removal: points farther than mean + this x stddev are removed"),
        // Pose: rigid registration (voxel grid, normals, FPFH, prerejective RANSAC, ICP)
        doubleParam("pose.registration.voxel_leaf_m", 0.005, "m", 0.001, 0.05,
                    "Registration: voxel grid leaf applied to both clouds first"),
        intParam("pose.registration.min_points", 30, "", 3, 100000,
                 "Registration: clouds with fewer points after downsampling are refused"),
        doubleParam("pose.registration.normal_radius_m", 0.015, "m", 0.002, 0.2,
                    "Registration: normal estimation search radius"),
        doubleParam("pose.registration.fpfh_radius_m", 0.035, "m", 0.003, 0.3,
                    "Registration: FPFH feature search radius (larger than the normal radius)"),
        intParam("pose.registration.coarse_iterations", 3000, "", 100, 1000000,
                 "Registration: RANSAC iterations of the prerejective coarse alignment"),
        intParam("pose.registration.coarse_randomness", 5, "", 1, 50,
                 "Registration: nearest FPFH matches each RANSAC sample picks from at random"),
        doubleParam("pose.registration.coarse_similarity", 0.9, "", 0.0, 0.99,
                    "Registration: edge-length similarity a RANSAC sample needs to be tried"),
        doubleParam("pose.registration.coarse_inlier_fraction", 0.4, "", 0.01, 1.0,
                    "Registration: share of source points a coarse alignment must fit"),
        doubleParam("pose.registration.coarse_max_distance_m", 0.0125, "m", 0.0005, 0.2,
                    "Registration: inlier distance during the coarse alignment"),
        boolParam("pose.registration.icp_enabled", true,
                  "Registration: refine the coarse alignment with ICP"),
        intParam("pose.registration.icp_iterations", 50, "", 1, 1000,
                 "Registration: ICP iteration cap"),
        doubleParam("pose.registration.icp_max_distance_m", 0.005, "m", 0.0005, 0.2,
                    "Registration: ICP ignores point pairs farther apart than this"),
        doubleParam("pose.registration.icp_start_distance_m", 0.02, "m", 0.0005, 0.2,
                    "Registration: ICP's first rejection distance; it halves down to the final"),
        doubleParam("pose.registration.inlier_distance_m", 0.003, "m", 0.0001, 0.05,
                    "Registration fitness: a source point this close to the target is an inlier"),
        // Coarse match: VFH of the target against the templates (paper section 3.3)
        doubleParam("pose.vfh.voxel_leaf_m", 0.005, "m", 0.001, 0.05,
                    "VFH: voxel grid leaf applied to the cloud before the descriptor"),
        doubleParam("pose.vfh.normal_radius_m", 0.015, "m", 0.002, 0.2,
                    "VFH: normal estimation search radius"),
        intParam("pose.vfh.min_points", 30, "", 3, 100000,
                 "VFH: clouds with fewer points after downsampling get no descriptor"),
        // Precise match: overlap filter (paper Eqs. 3-6)
        doubleParam("pose.overlap.fraction", 0.6, "", 0.0, 1.0,
                    "Overlap filter: keep the central f of each view's x-y box, f in [1/3, 1-2/k]"),
        // Precise match: keypoint registration (paper section 3.4)
        doubleParam("pose.keypoints.voxel_leaf_m", 0.004, "m", 0.001, 0.05,
                    "Keypoint registration: voxel grid leaf applied to both clouds first"),
        intParam("pose.keypoints.min_points", 30, "", 3, 100000,
                 "Keypoint registration: clouds with fewer points after downsampling are refused"),
        doubleParam("pose.keypoints.normal_radius_m", 0.015, "m", 0.002, 0.2,
                    "Keypoint registration: normal estimation search radius"),
        doubleParam("pose.keypoints.sift_min_scale_m", 0.004, "m", 0.001, 0.1,
                    "SIFT3D keypoints: standard deviation of the smallest scale"),
        intParam("pose.keypoints.sift_octaves", 3, "", 1, 8,
                 "SIFT3D keypoints: octaves, each doubling the scale"),
        intParam("pose.keypoints.sift_scales_per_octave", 4, "", 1, 16,
                 "SIFT3D keypoints: scales per octave"),
        doubleParam("pose.keypoints.sift_min_contrast", 0.0005, "", 0.0, 1.0,
                    "SIFT3D keypoints: least difference of Gaussians of the curvature"),
        intParam("pose.keypoints.min_keypoints", 5, "", 3, 10000,
                 "Keypoint registration: clouds with fewer SIFT3D keypoints are refused"),
        doubleParam("pose.keypoints.fpfh_radius_m", 0.025, "m", 0.003, 0.3,
                    "Keypoint registration: FPFH radius around each keypoint"),
        doubleParam("pose.keypoints.max_descriptor_distance", 50.0, "", 0.1, 1000.0,
                    "Keypoint registration: largest L2 FPFH distance (percent bins) of a match"),
        doubleParam("pose.keypoints.lrf_radius_m", 0.03, "m", 0.003, 0.3,
                    "Keypoint registration: BOARD local reference frame radius"),
        doubleParam("pose.keypoints.hough_bin_size_m", 0.02, "m", 0.001, 0.2,
                    "Hough grouping: bin size of the 3D vote space"),
        doubleParam("pose.keypoints.hough_threshold", 2.0, "", 0.5, 1000.0,
                    "Hough grouping: least (interpolated) votes a consistent group needs"),
        intParam("pose.keypoints.sac_iterations", 500, "", 1, 1000000,
                 "SAC-IA: iterations over the grouped keypoints"),
        doubleParam("pose.keypoints.sac_min_sample_distance_m", 0.02, "m", 0.0, 0.5,
                    "SAC-IA: least distance between the keypoints of one sample"),
        doubleParam("pose.keypoints.sac_max_correspondence_m", 0.01, "m", 0.0005, 0.2,
                    "SAC-IA: error truncation distance of a sample's score"),
        intParam("pose.keypoints.sac_randomness", 1, "", 1, 50,
                 "SAC-IA: nearest FPFH matches each sampled keypoint picks from at random"),
        doubleParam("pose.keypoints.inlier_distance_m", 0.003, "m", 0.0001, 0.05,
                    "Keypoint fitness: a source point this close to the target is an inlier"),
        intParam("pose.capture.k", 6, "views", 1, 72,
                 "Template capture: views taken equiangularly about the turntable axis"),
        doubleParam("pose.capture.max_axis_distance_m", 0.08, "m", 0.005, 0.5,
                    "Template capture: the object's centroid must lie this close to the axis"),
        choiceParam("pose.method", "vfh+model-icp",
                    {"vfh", "vfh+keypoints", "vfh+filtered-keypoints", "vfh+filtered-keypoints+icp",
                     "vfh+icp", "vfh+prerejective+icp", "vfh+model-icp"},
                    "Pose: the method the app uses (bench-pose compares them all)"),
        doubleParam("pose.estimate.min_inlier_ratio", 0.6, "", 0.0, 1.0,
                    "Pose: a fit with a smaller share of template points on the target is poor"),
        doubleParam("pose.estimate.max_rmse_m", 0.0025, "m", 0.0001, 0.05,
                    "Pose: a fit with a larger inlier RMSE is poor"),
        boolParam("pose.model.free_refinement", true,
                  "Pose (vfh+model-icp): a free 6-DoF ICP after the upright one (tilts)"),
        doubleParam("pose.model.fine_voxel_leaf_m", 0.005, "m", 0.0005, 0.02,
                    "Pose (vfh+model-icp): voxel leaf of the observed points in the fine upright "
                    "ICP (the coarse rounds use pose.registration.voxel_leaf_m)"),
        doubleParam("pose.model.free_voxel_leaf_m", 0.002, "m", 0.0005, 0.02,
                    "Pose (vfh+model-icp): voxel leaf of the observed points in the free ICP"),
        doubleParam("pose.model.planar_min_eigenvalue", 0.005, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): along the directions of motion the point-to-plane "
                    "distances hold less than this (per point, 0..1: a flat fork's slide along "
                    "the table), the upright ICP fits the points beyond the model's outline "
                    "(further than pose.model.voxel_leaf_m) point to point"),
        doubleParam("pose.model.tilt_min_eigenvalue", 0.02, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): the tilt-only ICP leaves out directions of motion "
                    "the points hold less than this (per point, 0..1)"),
        intParam("pose.model.tilt_rounds", 3, "", 1, 20,
                 "Pose (vfh+model-icp): rounds of the tilt-only ICP and the upright one after "
                 "it, in turn"),
        doubleParam("pose.model.min_tilt_deg", 2.5, "deg", 0.0, 90.0,
                    "Pose (vfh+model-icp): a free ICP tilting the object less is within its "
                    "noise: the object stays upright, unless the tilt gains "
                    "pose.model.small_tilt_inlier_gain"),
        doubleParam("pose.model.small_tilt_inlier_gain", 0.02, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): a tilt under pose.model.min_tilt_deg gaining this much "
                    "of the inlier share is kept (a long fork tilted 2 deg)"),
        doubleParam("pose.model.max_tilt_deg", 10.0, "deg", 0.0, 90.0,
                    "Pose (vfh+model-icp): a free ICP tilting the object more is not kept"),
        doubleParam("pose.model.max_tilt_error_deg", 1.5, "deg", 0.0, 90.0,
                    "Pose (vfh+model-icp): tilts are refined where the free ICP errs less on "
                    "the library's own views"),
        doubleParam("pose.model.free_inlier_loss", 0.02, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): a free ICP losing more of the inlier share is not kept"),
        doubleParam("pose.model.ambiguity_margin", 0.02, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): a rival turn within this inlier share is ambiguous"),
        doubleParam("pose.model.visibility_step_deg", 10.0, "deg", 1.0, 90.0,
                    "Pose (vfh+model-icp): a rival turned more than this is ambiguous; an "
                    "ambiguous turn is looked for in steps of this among the turns that keep out "
                    "of view what the camera did not see"),
        doubleParam("pose.model.visibility_ray_rad", 0.006, "rad", 0.001, 0.1,
                    "Pose (vfh+model-icp): rays of the model's visibility test are this far "
                    "apart (the nearest model point on each is seen)"),
        doubleParam("pose.model.visibility_explain_m", 0.006, "m", 0.0005, 0.05,
                    "Pose (vfh+model-icp): a model point in view is explained by an observed "
                    "point this close"),
        doubleParam("pose.model.visibility_tolerance", 0.01, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): turns leaving at most this share of the model's "
                    "points in view unexplained, more than the best turn, count as hidden"),
        doubleParam("pose.model.retry_inlier_ratio", 0.8, "", 0.0, 1.0,
                    "Pose (vfh+model-icp): a best fit with a smaller inlier share is searched "
                    "again from seeds tilted by pose.model.seed_tilt_deg"),
        doubleParam("pose.model.seed_tilt_deg", 4.0, "deg", 0.0, 45.0,
                    "Pose (vfh+model-icp): the tilt of the seeds of a repeated search"),
        intParam("pose.model.keep", 2, "", 1, 100,
                 "Pose (vfh+model-icp): seeds of distinct turns refined to the end"),
        doubleParam("pose.model.coarse_distance_m", 0.01, "m", 0.001, 0.1,
                    "Pose (vfh+model-icp): ICP rejection distance of the coarse round"),
        intParam("pose.model.coarse_iterations", 7, "", 1, 200,
                 "Pose (vfh+model-icp): ICP iterations per distance in the coarse round"),
        doubleParam("pose.target.min_height_m", 0.002, "m", 0.0, 0.05,
                    "Pose: object points this close to the table are left out of registration"),
        doubleParam("pose.model.voxel_leaf_m", 0.002, "m", 0.0005, 0.02,
                    "Pose (vfh+model-icp): voxel leaf of the model fused from all views"),
        doubleParam("pose.model.normal_radius_m", 0.008, "m", 0.002, 0.05,
                    "Pose (vfh+model-icp): normals of the fused model from the neighbours within "
                    "this (wider ones blur a spoon's bowl and its roll is found the wrong way)"),
        intParam("pose.model.templates", 4, "", 1, 72,
                 "Pose (vfh+model-icp): VFH-nearest templates ICP starts from"),
        intParam("pose.model.turns", 3, "", 1, 36,
                 "Pose (vfh+model-icp): turns about the table normal tried per template"),
        doubleParam("pose.stage.reestimate_m", 0.01, "m", 0.0, 1.0,
                    "Pose: estimate again when the locked object moved more than this"),
        textParam("pose.library_dir", "",
                  "Pose: folder of the template libraries (empty: the user's data folder)"),
        // Arm (Kinova Jaco 2): the robot's geometry and limits are its published data, in
        // core/arm/JacoKinematics.cpp; only how exactly IK must meet a target is tunable.
        doubleParam("arm.ik.position_tolerance_m", 0.0001, "m", 1e-6, 0.01,
                    "Arm IK: largest end-effector position error that counts as reached"),
        doubleParam("arm.ik.rotation_tolerance_rad", 0.01, "rad", 1e-5, 0.2,
                    "Arm IK: largest end-effector rotation error that counts as reached"),
        doubleParam("arm.linear.step_m", 0.005, "m", 0.0005, 0.05,
                    "Arm straight-line moves: largest distance between IK waypoints"),
        doubleParam("arm.linear.step_deg", 2.0, "deg", 0.1, 20.0,
                    "Arm straight-line moves: largest hand turn between IK waypoints"),
        doubleParam("arm.linear.max_joint_step_deg", 11.5, "deg", 0.5, 90.0,
                    "Arm straight-line moves: a larger joint turn between waypoints is refused"),
        doubleParam("arm.sim.finger_speed", 1.0, "1/s", 0.05, 20.0,
                    "Simulated arm: finger closure per second (1 = open to closed in 1 s)"),
        doubleParam("arm.sim.control_step_s", 0.01, "s", 0.001, 0.1,
                    "Simulated arm: control period; Stop takes effect within one step"),
        textParam("arm.mesh_dir", "",
                  "Arm look: folder of kinova-ros's STL meshes (empty: the shared data's)"),
        // Where the arm base is seen from the camera (the pose of the base in the camera frame,
        // OpenCV axes; rotation Rz(yaw) Ry(pitch) Rx(roll)), for a real camera: a simulated
        // scene knows its arm mount (scene "arm_base") and that is used instead. The defaults
        // are the demo scene's mount.
        doubleParam("arm.camera_to_base.x", 0.12, "m", -5.0, 5.0,
                    "Arm base position in the camera frame: x (image right)"),
        doubleParam("arm.camera_to_base.y", 0.3027, "m", -5.0, 5.0,
                    "Arm base position in the camera frame: y (image down)"),
        doubleParam("arm.camera_to_base.z", 0.4103, "m", -5.0, 5.0,
                    "Arm base position in the camera frame: z (forward)"),
        doubleParam("arm.camera_to_base.roll_deg", 180.0, "deg", -180.0, 180.0,
                    "Arm base rotation in the camera frame: roll about x (applied first)"),
        doubleParam("arm.camera_to_base.pitch_deg", -47.73, "deg", -90.0, 90.0,
                    "Arm base rotation in the camera frame: pitch about y"),
        doubleParam("arm.camera_to_base.yaw_deg", -90.0, "deg", -180.0, 180.0,
                    "Arm base rotation in the camera frame: yaw about z (applied last)"),
        // Grasp planning: the poses around the grasp and the clearance kept from the table.
        doubleParam("grasp.plan.pregrasp_distance_m", 0.10, "m", 0.0, 0.5,
                    "Grasp plan: pre-grasp this far back along the hand's approach axis"),
        doubleParam("grasp.plan.lift_height_m", 0.10, "m", 0.0, 0.5,
                    "Grasp plan: lift the object this far up along the table normal"),
        doubleParam("grasp.plan.table_margin_m", 0.04, "m", 0.0, 0.3,
                    "Grasp plan: arm axis, shoulder to wrist, kept this far above the table top"),
        doubleParam("grasp.plan.hand_clearance_m", 0.0, "m", -0.05, 0.1,
                    "Grasp plan: hand axis (wrist to tool point) at least this far above the top"),
        intParam(
            "grasp.plan.path_samples", 20, "", 2, 1000,
            "Grasp plan: samples of the joint move to the pre-grasp checked against the table"),
        // Simulated grasp outcome (grasp/GraspOutcome): closing and the geometric judgement.
        doubleParam("grasp.success.contact_tolerance_m", 0.002, "m", 0.0001, 0.02,
                    "Grasp outcome: a finger pad this close to the object touches it"),
        doubleParam("grasp.success.closure_step", 0.005, "", 0.0005, 0.1,
                    "Grasp outcome: finger closure advanced per step while closing"),
        doubleParam("grasp.success.opposing_angle_deg", 120.0, "deg", 0.0, 180.0,
                    "Grasp outcome: thumb and finger contact normals at least this far apart"),
        doubleParam("grasp.success.centre_offset_m", 0.06, "m", 0.0, 0.2,
                    "Grasp outcome: object centre at most this far from the pad-to-pad segment"),
        doubleParam("grasp.success.palm_penetration_m", 0.002, "m", 0.0, 0.05,
                    "Grasp outcome: deepest the hand may reach into the object"),
        doubleParam("grasp.success.table_margin_m", 0.0, "m", -0.02, 0.1,
                    "Grasp outcome: arm proxies lower than table top + this collide with it"),
        // Grasp execution (grasp/GraspExecution, pipeline/GraspStage): speeds and the abort.
        doubleParam("grasp.exec.joint_speed_fraction", 0.5, "", 0.05, 1.0,
                    "Grasp execution: move to the pre-grasp at this fraction of joint speeds"),
        doubleParam("grasp.exec.linear_speed_mps", 0.05, "m/s", 0.005, 0.2,
                    "Grasp execution: hand speed along the straight approach and lift"),
        doubleParam("grasp.exec.max_object_motion_m", 0.02, "m", 0.002, 0.2,
                    "Grasp execution: abort the approach when the object moves farther"),
        doubleParam("grasp.exec.max_frame_step_s", 0.5, "s", 0.01, 5.0,
                    "Grasp stage: longest arm time advanced for one frame (after a pause)"),
        doubleParam("grasp.jog.linear_speed_mps", 0.05, "m/s", 0.005, 0.2,
                    "Jog: hand speed of one Cartesian jog step"),
        doubleParam("grasp.replan.translation_m", 0.001, "m", 0.0, 0.05,
                    "Grasp stage: re-plan when the object's pose moves farther"),
        doubleParam("grasp.replan.rotation_deg", 0.5, "deg", 0.0, 10.0,
                    "Grasp stage: re-plan when the object's pose turns farther"),
        doubleParam("grasp.replan.joint_deg", 0.5, "deg", 0.0, 10.0,
                    "Grasp stage: re-plan when an arm joint turns farther"),
        // Cloud view
        intParam("cloud.display_stride", 2, "px", 1, 8,
                 "Keep every n-th pixel in each direction for the displayed cloud"),
    };
}

bool sameType(const ParameterSpec& spec, const ParameterValue& v) {
    switch (spec.type) {
        case ParameterType::Bool:
            return std::holds_alternative<bool>(v);
        case ParameterType::Int:
            return std::holds_alternative<int>(v);
        case ParameterType::Double:
            return std::holds_alternative<double>(v) || std::holds_alternative<int>(v);
        case ParameterType::Choice:
        case ParameterType::Text:
            return std::holds_alternative<std::string>(v);
    }
    return false;
}

const char* typeName(ParameterType type) {
    switch (type) {
        case ParameterType::Bool:
            return "a boolean";
        case ParameterType::Int:
            return "an integer";
        case ParameterType::Double:
            return "a number";
        case ParameterType::Choice:
        case ParameterType::Text:
            return "a string";
    }
    return "?";
}

/// Checks type and range; returns the normalised value or throws with a message naming the key.
ParameterValue checked(const ParameterSpec& spec, const ParameterValue& v) {
    if (!sameType(spec, v)) {
        throw ParameterError(spec.key + ": expected " + typeName(spec.type) + ", got " +
                             toString(v));
    }
    if (spec.type == ParameterType::Double) {
        const double d = std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
        if (!std::isfinite(d) || d < spec.min || d > spec.max) {
            throw ParameterError(spec.key + ": " + toString(d) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
        return d;
    }
    if (spec.type == ParameterType::Int) {
        const int i = std::get<int>(v);
        if (i < spec.min || i > spec.max) {
            throw ParameterError(spec.key + ": " + std::to_string(i) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
    }
    if (spec.type == ParameterType::Choice) {
        const auto& s = std::get<std::string>(v);
        bool allowed = false;
        std::string list;
        for (const auto& c : spec.choices) {
            allowed = allowed || c == s;
            list += (list.empty() ? "" : ", ") + c;
        }
        if (!allowed) throw ParameterError(spec.key + ": '" + s + "' is not one of " + list);
    }
    return v;
}

std::size_t indexOf(const std::string& key) {
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        if (table[i].key == key) return i;
    }
    throw ParameterError("unknown parameter '" + key + "'");
}

ParameterValue fromJsonValue(const nlohmann::json& j) {
    if (j.is_boolean()) return j.get<bool>();
    if (j.is_number_integer()) return j.get<int>();
    if (j.is_number_float()) return j.get<double>();
    if (j.is_string()) return j.get<std::string>();
    throw ParameterError("unsupported JSON value " + j.dump());
}

}  // namespace

const std::vector<ParameterSpec>& parameterTable() {
    static const std::vector<ParameterSpec> table = makeTable();
    return table;
}

const ParameterSpec& parameterSpec(const std::string& key) {
    return parameterTable()[indexOf(key)];
}

std::string toString(const ParameterValue& value) {
    return std::visit(
        [](const auto& v) -> std::string {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>) {
                return v ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
                return v;
            } else {
                std::ostringstream out;
                out << v;
                return out.str();
            }
        },
        value);
}

ParameterSet::ParameterSet() {
    for (const auto& spec : parameterTable()) values_.push_back(spec.defaultValue);
}

const ParameterValue& ParameterSet::get(const std::string& key) const {
    return values_[indexOf(key)];
}

bool ParameterSet::getBool(const std::string& key) const {
    return std::get<bool>(get(key));
}
int ParameterSet::getInt(const std::string& key) const {
    return std::get<int>(get(key));
}
double ParameterSet::getDouble(const std::string& key) const {
    return std::get<double>(get(key));
}
std::string ParameterSet::getChoice(const std::string& key) const {
    return std::get<std::string>(get(key));
}

void ParameterSet::set(const std::string& key, const ParameterValue& value) {
    const std::size_t i = indexOf(key);
    values_[i] = checked(parameterTable()[i], value);
}

std::string ParameterSet::toJson() const {
    nlohmann::json params = nlohmann::json::object();
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        std::visit([&](const auto& v) { params[table[i].key] = v; }, values_[i]);
    }
    return nlohmann::json{{"schema", kSchemaVersion}, {"parameters", params}}.dump(2);
}

ParameterSet ParameterSet::fromJson(const std::string& text) {
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw ParameterError(std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("parameters") || !root["parameters"].is_object()) {
        throw ParameterError("expected an object with a \"parameters\" object");
    }
    if (root.value("schema", 0) != kSchemaVersion) {
        throw ParameterError("unsupported schema version " +
                             root.value("schema", nlohmann::json()).dump() + " (this build reads " +
                             std::to_string(kSchemaVersion) + ")");
    }
    ParameterSet result;
    std::string problems;
    for (const auto& [key, value] : root["parameters"].items()) {
        try {
            result.set(key, fromJsonValue(value));
        } catch (const ParameterError& e) {
            problems += std::string(problems.empty() ? "" : "; ") + e.what();
        }
    }
    if (!problems.empty()) throw ParameterError(problems);
    return result;
}

ParameterSet ParameterSet::load(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ParameterError(path + ": cannot open the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    try {
        return fromJson(buffer.str());
    } catch (const ParameterError& e) {
        throw ParameterError(path + ": " + e.what());
    }
}

void ParameterSet::save(const std::string& path) const {
    try {
        writeFileAtomically(path, toJson() + '\n');
    } catch (const std::runtime_error& e) {
        throw ParameterError(e.what());
    }
}

bool changedUnder(const std::string& prefix, const ParameterSet& a, const ParameterSet& b) {
    for (const auto& spec : parameterTable()) {
        if (spec.key.rfind(prefix, 0) == 0 && a.get(spec.key) != b.get(spec.key)) return true;
    }
    return false;
}

}  // namespace lasergrasp::core
