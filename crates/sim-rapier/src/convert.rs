//! Conversions between nalgebra (the model's math) and glam (Rapier's math).

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};

pub(crate) fn vec_to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(crate) fn vec_from_rapier(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

pub(crate) fn rot_to_rapier(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

pub(crate) fn rot_from_rapier(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(q.w, q.x, q.y, q.z))
}

pub(crate) fn pose_to_rapier(p: &Isometry3<f64>) -> Pose {
    Pose::from_parts(vec_to_rapier(&p.translation.vector), rot_to_rapier(&p.rotation))
}

pub(crate) fn pose_from_rapier(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(vec_from_rapier(p.translation)), rot_from_rapier(p.rotation))
}

pub(crate) fn mat_to_rapier(m: &Matrix3<f64>) -> rapier3d_f64::math::Matrix {
    rapier3d_f64::math::Matrix::from_cols(
        vec_to_rapier(&m.column(0).into_owned()),
        vec_to_rapier(&m.column(1).into_owned()),
        vec_to_rapier(&m.column(2).into_owned()),
    )
}
