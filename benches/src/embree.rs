//! A minimal FFI to Intel Embree 3 (Debian's `libembree-dev`, 3.13) for the `geometry` bench:
//! one triangle mesh, `rtcIntersect1` and `rtcOccluded1`. Enabled by the `embree` feature.

use std::ffi::{c_char, c_uint, c_void};
use std::ptr;

use glam::Vec3;
use radiant_geometry::Ray;

type RtcDevice = *mut c_void;
type RtcScene = *mut c_void;
type RtcGeometry = *mut c_void;

const RTC_GEOMETRY_TYPE_TRIANGLE: c_uint = 0;
const RTC_BUFFER_TYPE_INDEX: c_uint = 0;
const RTC_BUFFER_TYPE_VERTEX: c_uint = 1;
const RTC_FORMAT_UINT3: c_uint = 0x5003;
const RTC_FORMAT_FLOAT3: c_uint = 0x9003;
const RTC_INVALID_GEOMETRY_ID: c_uint = u32::MAX;
const RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT: c_uint = 0;

/// `struct RTCIntersectContext` for `RTC_MAX_INSTANCE_LEVEL_COUNT == 1` and
/// `RTC_MIN_WIDTH == 0`, as Debian builds it (rtcore_config.h).
#[repr(C)]
struct RtcIntersectContext {
    flags: c_uint,
    filter: *const c_void,
    inst_id: [c_uint; 1],
}

/// `struct RTCRay` (16-byte aligned, 48 bytes).
#[repr(C, align(16))]
struct RtcRay {
    org: [f32; 3],
    tnear: f32,
    dir: [f32; 3],
    time: f32,
    tfar: f32,
    mask: c_uint,
    id: c_uint,
    flags: c_uint,
}

/// `struct RTCHit` (16-byte aligned, 32 bytes).
#[repr(C, align(16))]
struct RtcHit {
    ng: [f32; 3],
    u: f32,
    v: f32,
    prim_id: c_uint,
    geom_id: c_uint,
    inst_id: [c_uint; 1],
}

/// `struct RTCRayHit`.
#[repr(C)]
struct RtcRayHit {
    ray: RtcRay,
    hit: RtcHit,
}

#[link(name = "embree3")]
unsafe extern "C" {
    fn rtcNewDevice(config: *const c_char) -> RtcDevice;
    fn rtcReleaseDevice(device: RtcDevice);
    fn rtcNewScene(device: RtcDevice) -> RtcScene;
    fn rtcReleaseScene(scene: RtcScene);
    fn rtcNewGeometry(device: RtcDevice, kind: c_uint) -> RtcGeometry;
    fn rtcSetNewGeometryBuffer(
        geometry: RtcGeometry,
        kind: c_uint,
        slot: c_uint,
        format: c_uint,
        byte_stride: usize,
        item_count: usize,
    ) -> *mut c_void;
    fn rtcCommitGeometry(geometry: RtcGeometry);
    fn rtcAttachGeometry(scene: RtcScene, geometry: RtcGeometry) -> c_uint;
    fn rtcReleaseGeometry(geometry: RtcGeometry);
    fn rtcCommitScene(scene: RtcScene);
    fn rtcIntersect1(scene: RtcScene, context: *mut RtcIntersectContext, rayhit: *mut RtcRayHit);
    fn rtcOccluded1(scene: RtcScene, context: *mut RtcIntersectContext, ray: *mut RtcRay);
}

/// A committed Embree scene holding one triangle mesh (default build quality, medium).
pub struct EmbreeScene {
    device: RtcDevice,
    scene: RtcScene,
}

// SAFETY: Embree documents committed scenes as safe to query from any number of threads at
// once (rtcIntersect1/rtcOccluded1 are thread-safe); the handles are only released in Drop.
unsafe impl Send for EmbreeScene {}
// SAFETY: as above; `&EmbreeScene` only allows queries.
unsafe impl Sync for EmbreeScene {}

impl EmbreeScene {
    /// Builds the scene; panics if Embree fails to create its device.
    pub fn new(positions: &[Vec3], indices: &[[u32; 3]]) -> Self {
        // SAFETY: every call follows the Embree 3 API: handles come from the matching
        // constructors and are checked for null; the buffers returned by
        // rtcSetNewGeometryBuffer hold `item_count` items of `byte_stride` bytes (Embree pads
        // vertex buffers for its 16-byte loads), and we write exactly that many.
        unsafe {
            let device = rtcNewDevice(ptr::null());
            assert!(!device.is_null(), "rtcNewDevice failed");
            let scene = rtcNewScene(device);
            let geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            let vertices = rtcSetNewGeometryBuffer(
                geometry,
                RTC_BUFFER_TYPE_VERTEX,
                0,
                RTC_FORMAT_FLOAT3,
                12,
                positions.len(),
            )
            .cast::<[f32; 3]>();
            for (i, p) in positions.iter().enumerate() {
                vertices.add(i).write(p.to_array());
            }
            let tris = rtcSetNewGeometryBuffer(
                geometry,
                RTC_BUFFER_TYPE_INDEX,
                0,
                RTC_FORMAT_UINT3,
                12,
                indices.len(),
            )
            .cast::<[u32; 3]>();
            for (i, t) in indices.iter().enumerate() {
                tris.add(i).write(*t);
            }
            rtcCommitGeometry(geometry);
            rtcAttachGeometry(scene, geometry);
            rtcReleaseGeometry(geometry);
            rtcCommitScene(scene);
            Self { device, scene }
        }
    }

    fn context() -> RtcIntersectContext {
        RtcIntersectContext {
            flags: RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT,
            filter: ptr::null(),
            inst_id: [RTC_INVALID_GEOMETRY_ID],
        }
    }

    fn ray(r: &Ray) -> RtcRay {
        RtcRay {
            org: r.origin.to_array(),
            tnear: r.tmin,
            dir: r.direction.to_array(),
            time: 0.0,
            tfar: r.tmax,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        }
    }

    /// Closest hit with `rtcIntersect1`: `(t, triangle id)`.
    pub fn intersect(&self, r: &Ray) -> Option<(f32, u32)> {
        let mut context = Self::context();
        let mut rayhit = RtcRayHit {
            ray: Self::ray(r),
            hit: RtcHit {
                ng: [0.0; 3],
                u: 0.0,
                v: 0.0,
                prim_id: RTC_INVALID_GEOMETRY_ID,
                geom_id: RTC_INVALID_GEOMETRY_ID,
                inst_id: [RTC_INVALID_GEOMETRY_ID],
            },
        };
        // SAFETY: a committed scene, an initialised context and a valid RTCRayHit.
        unsafe { rtcIntersect1(self.scene, &mut context, &mut rayhit) };
        (rayhit.hit.geom_id != RTC_INVALID_GEOMETRY_ID)
            .then_some((rayhit.ray.tfar, rayhit.hit.prim_id))
    }

    /// Occlusion with `rtcOccluded1` (Embree sets `tfar` to -inf on a hit).
    pub fn occluded(&self, r: &Ray) -> bool {
        let mut context = Self::context();
        let mut ray = Self::ray(r);
        // SAFETY: a committed scene, an initialised context and a valid RTCRay.
        unsafe { rtcOccluded1(self.scene, &mut context, &mut ray) };
        ray.tfar == f32::NEG_INFINITY
    }
}

impl Drop for EmbreeScene {
    fn drop(&mut self) {
        // SAFETY: both handles were created in `new` and are released exactly once.
        unsafe {
            rtcReleaseScene(self.scene);
            rtcReleaseDevice(self.device);
        }
    }
}
