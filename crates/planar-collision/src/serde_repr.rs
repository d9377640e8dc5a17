//! The `serde` feature for [`Scene`]: a scene serialises as its robot,
//! obstacles, safety distance, start and goal (internal units; the robot is
//! embedded, the path of a robot file is not kept), and deserialises
//! through [`Scene::new`], so that an invalid scene (a start in collision
//! or outside the limits, a goal of the wrong length...) is a
//! deserialisation error.

use planar_geometry::Polygon;
use planar_kinematics::Robot;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::scene::{Goal, Scene};

/// A [`Scene`]'s parts, borrowed for serialising.
#[derive(Serialize)]
#[serde(rename = "Scene")]
struct SceneRef<'a> {
    robot: &'a Robot,
    obstacles: &'a [Polygon],
    safety_distance: f64,
    start: &'a [f64],
    goal: &'a Goal,
}

/// A [`Scene`]'s parts, deserialised, then validated by [`Scene::new`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
struct SceneRepr {
    robot: Robot,
    obstacles: Vec<Polygon>,
    safety_distance: f64,
    start: Vec<f64>,
    goal: Goal,
}

impl Serialize for Scene {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SceneRef {
            robot: self.robot(),
            obstacles: self.obstacles(),
            safety_distance: self.safety_distance(),
            start: self.start(),
            goal: self.goal(),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Scene {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Scene, D::Error> {
        let SceneRepr {
            robot,
            obstacles,
            safety_distance,
            start,
            goal,
        } = SceneRepr::deserialize(deserializer)?;
        Scene::new(robot, obstacles, safety_distance, start, goal).map_err(serde::de::Error::custom)
    }
}
