//! The official Foxglove JSON Schemas the derived channels use, embedded
//! (copied from `@foxglove/schemas`, MIT; see tools/foxglove/schemas).

pub const FRAME_TRANSFORMS: &str = include_str!("../schemas/FrameTransforms.json");
pub const SCENE_UPDATE: &str = include_str!("../schemas/SceneUpdate.json");
pub const POINT_CLOUD: &str = include_str!("../schemas/PointCloud.json");
pub const POSES_IN_FRAME: &str = include_str!("../schemas/PosesInFrame.json");
