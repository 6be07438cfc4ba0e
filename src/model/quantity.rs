//! The named quantities of balls, walls, contacts and the model: one table
//! per kind of object, each row a PFC keyword with its unit, its getter and,
//! where a user may set it, its setter. Histories, `ball attribute`, `wall
//! attribute`, picture colours and contours, and the rhai getters all read
//! these tables, so a quantity is spelled in one place.
//!
//! A vector quantity (`velocity`) also names its components (`velocity-x`,
//! `velocity-y`); as a plain number it means its magnitude (a colour, a
//! contour). Setters go through the world's private parts and keep its
//! invariants (moving a ball or changing its radius marks the contacts for a
//! new search).
//!
//! Adding a quantity: one row in the table of its kind (and, for rhai, a
//! `script` name).

use super::World;
use crate::math::Vec2;

/// Which part of a quantity a name means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The whole value: a number, or a vector's magnitude as a number.
    Whole,
    /// The x component of a vector.
    X,
    /// The y component of a vector.
    Y,
}

/// A quantity's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A number.
    Scalar(f64),
    /// A vector.
    Vector(Vec2),
}

impl Value {
    /// The part `p` as a number (a vector's magnitude for [`Part::Whole`]).
    pub fn part(self, p: Part) -> f64 {
        match (self, p) {
            (Value::Scalar(x), _) => x,
            (Value::Vector(v), Part::Whole) => v.length(),
            (Value::Vector(v), Part::X) => v.x,
            (Value::Vector(v), Part::Y) => v.y,
        }
    }
}

/// The smallest value a settable quantity accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// Any finite value.
    None,
    /// Zero or more.
    NonNegative,
    /// More than zero.
    Positive,
}

impl Bound {
    /// Whether `x` is allowed.
    pub fn admits(self, x: f64) -> bool {
        match self {
            Bound::None => x.is_finite(),
            Bound::NonNegative => x >= 0.0 && x.is_finite(),
            Bound::Positive => x > 0.0 && x.is_finite(),
        }
    }
    /// What the bound asks for, as in "must be {}".
    pub fn wording(self) -> &'static str {
        match self {
            Bound::None => "finite",
            Bound::NonNegative => "zero or positive",
            Bound::Positive => "positive",
        }
    }
}

/// One row of a quantity table for objects of type index `I`
/// (a storage index, or `()` for the model).
pub struct Quantity<I: Copy + 'static> {
    /// Keyword.
    pub name: &'static str,
    /// Names of the components of a vector quantity ("" for a number).
    pub xy: [&'static str; 2],
    /// Unit (SI, unit thickness).
    pub unit: &'static str,
    /// Name of the rhai property (`b.vel`), "" for none.
    pub script: &'static str,
    /// Getter.
    pub get: fn(&World, I) -> Value,
    /// Setter of the whole value, if users may set it.
    pub set: Option<fn(&mut World, I, Value)>,
    /// The smallest value the setter accepts (numbers only).
    pub bound: Bound,
}

impl<I: Copy + 'static> Quantity<I> {
    /// Whether the quantity is a vector.
    pub fn is_vector(&self) -> bool {
        !self.xy[0].is_empty()
    }
    /// The name of part `p`.
    pub fn part_name(&self, p: Part) -> &'static str {
        match p {
            Part::Whole => self.name,
            Part::X => self.xy[0],
            Part::Y => self.xy[1],
        }
    }
    /// The label of part `p` with its unit, for pictures: `velocity-x [m/s]`
    /// (a quantity without a unit, an id, is its name).
    pub fn label(&self, p: Part) -> String {
        if self.unit.is_empty() {
            self.part_name(p).to_string()
        } else {
            format!("{} [{}]", self.part_name(p), self.unit)
        }
    }
    /// Sets part `p` of the value to `x` (a component keeps the other one).
    pub fn set_part(&self, w: &mut World, i: I, p: Part, x: f64) {
        let Some(set) = self.set else { return };
        let v = match ((self.get)(w, i), p) {
            (Value::Vector(mut v), Part::X) => {
                v.x = x;
                Value::Vector(v)
            }
            (Value::Vector(mut v), Part::Y) => {
                v.y = x;
                Value::Vector(v)
            }
            (Value::Vector(_), Part::Whole) => Value::Vector(Vec2::new(x, x)),
            (Value::Scalar(_), _) => Value::Scalar(x),
        };
        set(w, i, v);
    }
}

/// A quantity table.
pub struct Table<I: Copy + 'static> {
    /// The rows.
    pub rows: &'static [Quantity<I>],
    /// Other spellings: (alias, the name it means).
    pub aliases: &'static [(&'static str, &'static str)],
}

impl<I: Copy + 'static> Table<I> {
    /// The row and part a keyword names (exact, case-insensitive; aliases
    /// included).
    pub fn find(&self, word: &str) -> Option<(&'static Quantity<I>, Part)> {
        let w = word.to_ascii_lowercase();
        let w = self
            .aliases
            .iter()
            .find(|(a, _)| *a == w)
            .map_or(w.as_str(), |(_, n)| n);
        self.rows.iter().find_map(|q| {
            if q.name == w {
                Some((q, Part::Whole))
            } else if q.is_vector() && q.xy[0] == w {
                Some((q, Part::X))
            } else if q.is_vector() && q.xy[1] == w {
                Some((q, Part::Y))
            } else {
                None
            }
        })
    }
    /// The number keyword `name` (canonical, lower case: a row's name or
    /// component) gives for object `i`; `None` for a name not in the table.
    /// Unlike [`Table::find`] it does not allocate, for per-object use.
    pub fn number(&self, w: &World, i: I, name: &str) -> Option<f64> {
        self.rows.iter().find_map(|q| {
            let part = if q.name == name {
                Part::Whole
            } else if q.is_vector() && q.xy[0] == name {
                Part::X
            } else if q.is_vector() && q.xy[1] == name {
                Part::Y
            } else {
                return None;
            };
            Some((q.get)(w, i).part(part))
        })
    }
    /// Every keyword: each row's name, then its components, then the
    /// aliases; `settable` keeps only the quantities users may set.
    pub fn keywords(&self, settable: bool) -> Vec<&'static str> {
        let mut v = Vec::new();
        for q in self.rows {
            if settable && q.set.is_none() {
                continue;
            }
            v.push(q.name);
            if q.is_vector() {
                v.extend(q.xy);
            }
        }
        for (a, n) in self.aliases {
            if self
                .find(n)
                .is_some_and(|(q, _)| !settable || q.set.is_some())
            {
                v.push(a);
            }
        }
        v
    }
    /// Keywords of the numbers the table gives: scalars and vector
    /// components, not whole vectors (histories record numbers).
    pub fn number_keywords(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        for q in self.rows {
            if q.is_vector() {
                v.extend(q.xy);
            } else {
                v.push(q.name);
            }
        }
        v
    }
    /// [`Self::number_keywords`] and the aliases that name a number (PFC 5's
    /// `xvelocity`); [`Self::number_name`] gives the canonical keyword.
    pub fn number_keywords_and_aliases(&self) -> Vec<&'static str> {
        let mut v = self.number_keywords();
        for (a, _) in self.aliases {
            if self
                .find(a)
                .is_some_and(|(q, p)| !q.is_vector() || p != Part::Whole)
            {
                v.push(a);
            }
        }
        v
    }
    /// The canonical keyword of a number keyword or alias.
    pub fn number_name(&self, word: &str) -> Option<&'static str> {
        self.find(word).map(|(q, p)| q.part_name(p))
    }
}

const fn q<I: Copy + 'static>(
    name: &'static str,
    unit: &'static str,
    script: &'static str,
    get: fn(&World, I) -> Value,
) -> Quantity<I> {
    Quantity {
        name,
        xy: ["", ""],
        unit,
        script,
        get,
        set: None,
        bound: Bound::None,
    }
}

const fn vq<I: Copy + 'static>(
    name: &'static str,
    xy: [&'static str; 2],
    unit: &'static str,
    script: &'static str,
    get: fn(&World, I) -> Value,
) -> Quantity<I> {
    Quantity {
        xy,
        ..q(name, unit, script, get)
    }
}

fn s(x: f64) -> Value {
    Value::Scalar(x)
}
fn v(x: Vec2) -> Value {
    Value::Vector(x)
}
fn num(x: Value) -> f64 {
    x.part(Part::Whole)
}
fn vec(x: Value) -> Vec2 {
    match x {
        Value::Vector(v) => v,
        Value::Scalar(s) => Vec2::new(s, s),
    }
}

/// Quantities of a ball (by storage index).
pub static BALL: Table<usize> = Table {
    rows: &[
        Quantity {
            set: Some(|w, i, x| {
                w.bodies.balls.pos[i] = vec(x);
                w.search.invalidate();
            }),
            ..vq(
                "position",
                ["position-x", "position-y"],
                "m",
                "pos",
                |w, i| v(w.bodies.balls.pos[i]),
            )
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.vel[i] = vec(x)),
            ..vq(
                "velocity",
                ["velocity-x", "velocity-y"],
                "m/s",
                "vel",
                |w, i| v(w.bodies.balls.vel[i]),
            )
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.disp[i] = vec(x)),
            ..vq(
                "displacement",
                ["displacement-x", "displacement-y"],
                "m",
                "disp",
                |w, i| v(w.bodies.balls.disp[i]),
            )
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.set_force_app(i, vec(x))),
            ..vq(
                "force-applied",
                ["force-applied-x", "force-applied-y"],
                "N",
                "force_app",
                |w, i| v(w.bodies.balls.force_app(i)),
            )
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.force_contact[i] = vec(x)),
            ..vq(
                "force-contact",
                ["force-contact-x", "force-contact-y"],
                "N",
                "force_contact",
                |w, i| v(w.bodies.balls.force_contact[i]),
            )
        },
        vq(
            "force-unbalanced",
            ["force-unbalanced-x", "force-unbalanced-y"],
            "N",
            "force_unbal",
            |w, i| v(w.bodies.balls.force_unbalanced(i, w.setup.gravity)),
        ),
        Quantity {
            set: Some(|w, i, x| {
                w.bodies.balls.radius[i] = num(x);
                w.search.invalidate();
            }),
            bound: Bound::Positive,
            ..q("radius", "m", "radius", |w, i| s(w.bodies.balls.radius[i]))
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.density[i] = num(x)),
            bound: Bound::Positive,
            ..q("density", "kg/m^3", "density", |w, i| {
                s(w.bodies.balls.density[i])
            })
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.damp[i] = num(x)),
            bound: Bound::NonNegative,
            ..q("damp", "-", "damp", |w, i| s(w.bodies.balls.damp[i]))
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.spin[i] = num(x)),
            ..q("spin", "rad/s", "spin", |w, i| s(w.bodies.balls.spin[i]))
        },
        q("rotation", "rad", "rotation", |w, i| {
            s(w.bodies.balls.rotation[i])
        }),
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.set_moment_app(i, num(x))),
            ..q("moment-applied", "N m", "", |w, i| {
                s(w.bodies.balls.moment_app(i))
            })
        },
        Quantity {
            set: Some(|w, i, x| w.bodies.balls.moment_contact[i] = num(x)),
            ..q("moment-contact", "N m", "", |w, i| {
                s(w.bodies.balls.moment_contact[i])
            })
        },
        q("mass", "kg", "mass", |w, i| s(w.bodies.balls.mass(i))),
        // The mass the law of motion uses (density-scaled by `timestep
        // scale`; the mass otherwise), for inertial numbers.
        q("mass-inertial", "kg", "mass_inertial", |w, i| {
            s(w.bodies.balls.mass(i) * w.bodies.balls.mass_scale(i))
        }),
        q("id", "", "", |w, i| s(w.bodies.balls.id[i] as f64)),
    ],
    aliases: &[
        ("xvelocity", "velocity-x"),
        ("yvelocity", "velocity-y"),
        ("contactforce", "force-contact"),
        // More PFC 5 names.
        ("contactmoment", "moment-contact"),
        ("appliedforce", "force-applied"),
        ("appliedmoment", "moment-applied"),
        ("xdisplacement", "displacement-x"),
        ("ydisplacement", "displacement-y"),
        ("xposition", "position-x"),
        ("yposition", "position-y"),
    ],
};

/// Quantities of a wall (by storage index).
pub static WALL: Table<usize> = Table {
    rows: &[
        Quantity {
            set: Some(|w, k, x| w.move_wall_to(k, vec(x))),
            ..vq(
                "position",
                ["position-x", "position-y"],
                "m",
                "pos",
                |w, k| v(w.bodies.walls[k].centroid()),
            )
        },
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].vel = vec(x)),
            ..vq(
                "velocity",
                ["velocity-x", "velocity-y"],
                "m/s",
                "vel",
                |w, k| v(w.bodies.walls[k].vel),
            )
        },
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].disp = vec(x)),
            ..vq(
                "displacement",
                ["displacement-x", "displacement-y"],
                "m",
                "disp",
                |w, k| v(w.bodies.walls[k].disp),
            )
        },
        vq(
            "force-contact",
            ["force-contact-x", "force-contact-y"],
            "N",
            "force_contact",
            |w, k| v(w.bodies.walls[k].force_contact),
        ),
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].spin = num(x)),
            ..q("spin", "rad/s", "spin", |w, k| s(w.bodies.walls[k].spin))
        },
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].rot_center = Some(vec(x))),
            ..vq(
                "rotation-center",
                ["rotation-center-x", "rotation-center-y"],
                "m",
                "",
                |w, k| v(w.bodies.walls[k].rotation_center()),
            )
        },
        q("rotation", "rad", "rotation", |w, k| {
            s(w.bodies.walls[k].rotation)
        }),
        q("moment-contact", "N m", "", |w, k| {
            s(w.bodies.walls[k].moment_contact)
        }),
        // The built-in servo (`wall servo`; FISH `wall.servo.force.x`).
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].servo.set_force(vec(x))),
            ..vq(
                "servo-force",
                ["servo-force-x", "servo-force-y"],
                "N",
                "servo_force",
                |w, k| v(w.bodies.walls[k].servo.force),
            )
        },
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].servo.gain_factor = num(x)),
            bound: Bound::Positive,
            ..q("servo-gain-factor", "", "servo_gain", |w, k| {
                s(w.bodies.walls[k].servo.gain_factor)
            })
        },
        Quantity {
            set: Some(|w, k, x| w.bodies.walls[k].servo.vmax = Some(num(x))),
            bound: Bound::Positive,
            // Infinite while no limit is set.
            ..q("servo-velocity-max", "m/s", "servo_vmax", |w, k| {
                s(w.bodies.walls[k].servo.vmax.unwrap_or(f64::INFINITY))
            })
        },
    ],
    aliases: &[
        ("xvelocity", "velocity-x"),
        ("yvelocity", "velocity-y"),
        ("center-rotation", "rotation-center"),
    ],
};

/// Quantities of a contact (by storage index).
pub static CONTACT: Table<usize> = Table {
    rows: &[
        q("force-normal", "N", "force_normal", |w, i| {
            s(w.contacts.list[i].fn_)
        }),
        q("force-shear", "N", "force_shear", |w, i| {
            s(w.contacts.list[i].fs)
        }),
        vq("force", ["force-x", "force-y"], "N", "force", |w, i| {
            v(w.contacts.list[i].force())
        }),
        q("gap", "m", "gap", |w, i| s(w.contacts.list[i].gap)),
        vq(
            "position",
            ["position-x", "position-y"],
            "m",
            "pos",
            |w, i| v(w.contact_point(&w.contacts.list[i])),
        ),
        vq("normal", ["normal-x", "normal-y"], "-", "normal", |w, i| {
            v(w.contacts.list[i].normal)
        }),
        q("moment", "N m", "moment", |w, i| {
            s(w.contacts.list[i].moment)
        }),
        q("active", "-", "", |w, i| {
            s(w.contacts.list[i].active as u8 as f64)
        }),
    ],
    aliases: &[],
};

/// Quantities of clumps (by storage index), for `clump history` and clump
/// ranges; the rhai clump handle has getters of its own
/// (`crate::script::clump_api`) under the same script names.
pub static CLUMP: Table<usize> = Table {
    rows: &[
        vq(
            "position",
            ["position-x", "position-y"],
            "m",
            "pos",
            |w, k| v(w.bodies.clumps.pos[k]),
        ),
        vq(
            "velocity",
            ["velocity-x", "velocity-y"],
            "m/s",
            "vel",
            |w, k| v(w.bodies.clumps.vel[k]),
        ),
        q("spin", "rad/s", "spin", |w, k| s(w.bodies.clumps.spin[k])),
        vq(
            "displacement",
            ["displacement-x", "displacement-y"],
            "m",
            "disp",
            |w, k| v(w.bodies.clumps.disp[k]),
        ),
        q("mass", "kg", "mass", |w, k| s(w.bodies.clumps.mass(k))),
        q("mass-inertial", "kg", "mass_inertial", |w, k| {
            s(w.bodies.clumps.mass(k) * w.bodies.clumps.scales(k).0)
        }),
        q("moi", "kg m^2", "moi", |w, k| s(w.bodies.clumps.moi(k))),
        q("area", "m^2", "area", |w, k| {
            s(w.bodies.clumps.props[k].area)
        }),
        q("density", "kg/m^3", "density", |w, k| {
            s(w.bodies.clumps.density[k])
        }),
        q("damp", "-", "damp", |w, k| s(w.bodies.clumps.damp[k])),
        q("orientation", "deg", "orientation", |w, k| {
            s(w.bodies.clumps.angle[k].to_degrees())
        }),
        q("axis", "deg", "axis", |w, k| {
            s(w.bodies.clumps.axis(k).to_degrees())
        }),
        vq(
            "force-contact",
            ["force-contact-x", "force-contact-y"],
            "N",
            "force_contact",
            |w, k| v(w.bodies.clumps.force_contact[k]),
        ),
        q("moment-contact", "N m", "moment_contact", |w, k| {
            s(w.bodies.clumps.moment_contact[k])
        }),
    ],
    aliases: &[],
};

/// Quantities of the model as a whole.
pub static MECH: Table<()> = Table {
    rows: &[
        q("time-total", "s", "age", |w, _| s(w.clock.time)),
        q("ratio", "-", "ratio", |w, _| s(w.ratios().average)),
        q("ratio-average", "-", "ratio_average", |w, _| {
            s(w.ratios().average)
        }),
        q("ratio-maximum", "-", "ratio_maximum", |w, _| {
            s(w.ratios().maximum)
        }),
        q("ratio-local", "-", "ratio_local", |w, _| {
            s(w.ratios().local)
        }),
        q("unbalanced-average", "N", "", |w, _| {
            s(w.ratios().unbal_average)
        }),
        q("unbalanced-maximum", "N", "", |w, _| {
            s(w.ratios().unbal_maximum)
        }),
        q("cycles-total", "-", "", |w, _| s(w.clock.step as f64)),
        q("timestep", "s", "timestep", |w, _| s(w.clock.dt)),
        q("coordination", "-", "coordination", |w, _| {
            s(w.coordination_number())
        }),
        q("clump-axis-mean", "deg", "clump_axis_mean", |w, _| {
            s(w.clump_axis_stats().0)
        }),
        q("clump-axis-strength", "-", "clump_axis_strength", |w, _| {
            s(w.clump_axis_stats().1)
        }),
        q("clump-fabric-xx", "-", "clump_fabric_xx", |w, _| {
            s(w.clump_axis_stats().2[0])
        }),
        q("clump-fabric-xy", "-", "clump_fabric_xy", |w, _| {
            s(w.clump_axis_stats().2[1])
        }),
        q("clump-fabric-yy", "-", "clump_fabric_yy", |w, _| {
            s(w.clump_axis_stats().2[2])
        }),
        q("clump-anisotropy", "-", "clump_anisotropy", |w, _| {
            s(2.0 * w.clump_axis_stats().1)
        }),
    ],
    aliases: &[("age", "time-total"), ("aratio", "ratio-average")],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_components_and_aliases_resolve() {
        let (qq, p) = BALL.find("velocity-y").unwrap();
        assert_eq!((qq.name, p), ("velocity", Part::Y));
        let (qq, p) = BALL.find("XVELOCITY").unwrap();
        assert_eq!((qq.name, p), ("velocity", Part::X));
        assert!(BALL.find("velo").is_none());
        let settable = BALL.keywords(true);
        assert!(settable.contains(&"radius") && !settable.contains(&"mass"));
        assert!(!BALL.number_keywords().contains(&"velocity"));
        assert_eq!(MECH.find("age").unwrap().0.name, "time-total");
    }

    #[test]
    fn every_keyword_is_unique_in_its_table() {
        for (kind, kws) in [
            ("ball", BALL.keywords(false)),
            ("wall", WALL.keywords(false)),
            ("contact", CONTACT.keywords(false)),
            ("mech", MECH.keywords(false)),
            ("clump", CLUMP.keywords(false)),
        ] {
            let mut k = kws.clone();
            k.sort_unstable();
            assert!(
                k.windows(2).all(|w| w[0] != w[1]),
                "{kind}: duplicate keyword in {kws:?}"
            );
        }
    }
}
