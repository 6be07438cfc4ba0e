//! Models and properties of contacts: which CMAT slot a new contact gets,
//! installing a configured model on a row, inheritance from the ends'
//! surface properties (reference §5.1, §5.5), and the edits of existing
//! contacts (`contact model`, `contact property`, `contact method`,
//! `contact cmat apply`, `c.set_prop`).
//!
//! Every edit is a transaction: the new rows are computed and checked on
//! copies first, and the contacts change only when all of them passed, so a
//! refused edit leaves the model as it was. A new edit of contacts follows
//! the same two passes.

use super::cmat::CmatSlot;
use super::contact::ContactKind;
use super::{Error, World};
use crate::contact_models::{find_prop, ContactModel, EndProps, PropValue, Registry};
use crate::math::Vec2;

/// The two ends of a contact, for inheritance.
struct Ends<'a> {
    w: &'a World,
    kind: ContactKind,
    e1: usize,
    e2: usize,
}

impl EndProps for Ends<'_> {
    fn pair(&self, name: &str) -> Option<(f64, f64)> {
        let b = &self.w.bodies;
        let a = b.balls.prop(name, self.e1)?;
        let z = match self.kind {
            ContactKind::BallBall => b.balls.prop(name, self.e2),
            ContactKind::BallFacet => b.walls[self.e2].props.get(name).copied(),
        }?;
        Some((a, z))
    }
}

/// Why an edit of contact properties was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PropEditError {
    /// No contact's model has a property of that name (the first contact
    /// and its model are named).
    #[error("contact {contact} has model {model}, which has no property {name} (nor has any other contact in the range)")]
    NoProperty {
        /// The contact id.
        contact: u64,
        /// Its model.
        model: &'static str,
        /// The name given.
        name: String,
    },
    /// The model refused a value (`name`), or the row it made.
    #[error("{message}")]
    Refused {
        /// The property whose value (or whose row) was refused.
        name: String,
        /// The model's reason.
        message: String,
    },
}

impl World {
    /// The CMAT slot a new contact receives: the first entry whose range
    /// holds it, else the default of its kind.
    pub fn cmat_slot_for(
        &self,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        point: Vec2,
    ) -> Option<&CmatSlot> {
        let cmat = &self.setup.cmat;
        for (slot, range) in &cmat.entries {
            if range.matches_new_contact(self, kind, e1, e2, point) {
                return Some(slot);
            }
        }
        if cmat.pebble_defaults.iter().all(|d| d.is_none()) {
            return cmat.defaults[kind.index()].as_ref();
        }
        cmat.default_for(self.ends_type(kind, e1, e2))
    }

    /// Runs property inheritance for one slot row (reference §5.5): the
    /// model combines the surface properties of both ends for each
    /// inheritable property whose flag is on ([`ContactModel::inherit`]).
    pub fn inherit_row(
        &self,
        model: usize,
        inherit: u64,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        row: &mut [f64],
    ) -> Result<(), String> {
        if inherit == 0 {
            return Ok(());
        }
        let ends = Ends {
            w: self,
            kind,
            e1,
            e2,
        };
        self.models
            .registry
            .get(model)
            .get()
            .inherit(row, inherit, &ends)
    }

    /// Installs a configured model on an (existing or new) contact row:
    /// prototype values, inheritance, methods. Returns the inheritance
    /// flags; errors come from inheritance and methods.
    pub fn install(
        &self,
        slot: &CmatSlot,
        kind: ContactKind,
        e1: usize,
        e2: usize,
        gap: f64,
        row: &mut [f64],
    ) -> Result<u64, String> {
        let n = slot.row.len();
        row.iter_mut().for_each(|v| *v = 0.0);
        row[..n].copy_from_slice(&slot.row);
        self.inherit_row(slot.model, slot.inherit, kind, e1, e2, row)?;
        let mut inherit = slot.inherit;
        let geom = self.end_geometry(kind, e1, e2, gap);
        let m = self.models.registry.get(slot.model).get();
        for (mi, args) in &slot.methods {
            inherit &= !m.method(row, *mi, args, &geom)?;
        }
        m.created(row, &geom);
        Ok(inherit)
    }

    /// Re-runs inheritance on every contact (start of cycling; `ball property`).
    /// Every inheritable value is applied that the models accept; the first
    /// refusal is returned (cycling then stops and names it).
    pub fn update_inheritance(&mut self) -> Result<(), Error> {
        let stride = self.contacts.stride;
        let mut data = std::mem::take(&mut self.contacts.data);
        let mut first = Ok(());
        for (i, c) in self.contacts.list.iter().enumerate() {
            if c.inherit != 0 {
                let r = self.inherit_row(
                    c.model as usize,
                    c.inherit,
                    c.kind,
                    c.e1 as usize,
                    c.e2 as usize,
                    &mut data[i * stride..(i + 1) * stride],
                );
                if let (Err(message), true) = (r, first.is_ok()) {
                    first = Err(Error::Contact {
                        id: c.id,
                        who: self
                            .models
                            .registry
                            .get(c.model as usize)
                            .get()
                            .name()
                            .to_string(),
                        message,
                    });
                }
            }
        }
        self.contacts.data = data;
        first
    }

    /// Sets properties of the contacts `sel` (`contact property`,
    /// `c.set_prop`): each `(name, value, inheritance)` on every contact
    /// whose model has the property.
    /// An explicit value switches the property's inheritance off unless the
    /// flag is `Some(true)`. All rows are checked first; on a refusal
    /// nothing changes.
    pub fn set_contact_props(
        &mut self,
        sel: &[usize],
        vals: &[(String, PropValue, Option<bool>)],
    ) -> Result<(), PropEditError> {
        let reg = &self.models.registry;
        // A property goes to the contacts whose model has it (PFC's files
        // set bond strengths over ranges that also hold unbonded models);
        // one that no contact has is an error.
        let model_of = |c: usize| reg.get(self.contacts.list[c].model as usize).get();
        for (name, _, _) in vals {
            if let Some(&c) = sel.first() {
                if !sel
                    .iter()
                    .any(|&c| find_prop(model_of(c).props(), name).is_some())
                {
                    return Err(PropEditError::NoProperty {
                        contact: self.contacts.list[c].id,
                        model: model_of(c).name(),
                        name: name.clone(),
                    });
                }
            }
        }
        for &c in sel {
            let m = model_of(c);
            let mut row = self.contacts.row(c).to_vec();
            for (name, v, _) in vals {
                let Some(pi) = find_prop(m.props(), name) else {
                    continue;
                };
                m.set_prop(&mut row, pi, v)
                    .map_err(|message| PropEditError::Refused {
                        name: name.clone(),
                        message,
                    })?;
            }
            m.validate(&row).map_err(|message| PropEditError::Refused {
                name: vals.last().map(|v| v.0.clone()).unwrap_or_default(),
                message,
            })?;
        }
        for &c in sel {
            let m = self
                .models
                .registry
                .get(self.contacts.list[c].model as usize)
                .clone();
            let m = m.get();
            let mut row = self.contacts.row(c).to_vec();
            let mut inh = self.contacts.list[c].inherit;
            for (name, v, flag) in vals {
                if let Some(pi) = find_prop(m.props(), name) {
                    let _ = m.set_prop(&mut row, pi, v);
                    if pi < 64 {
                        if *flag == Some(true) && m.props()[pi].inherit.is_some() {
                            inh |= 1 << pi;
                        } else {
                            inh &= !(1 << pi);
                        }
                    }
                }
            }
            self.contacts.row_mut(c)[..row.len()].copy_from_slice(&row);
            self.contacts.list[c].inherit = inh;
        }
        if vals.iter().any(|v| v.2 == Some(true)) {
            // A refused inherited value is reported when cycling starts.
            let _ = self.update_inheritance();
        }
        self.validate_contacts(Some(sel))
            .map_err(|e| PropEditError::Refused {
                name: vals.last().map(|v| v.0.clone()).unwrap_or_default(),
                message: e.to_string(),
            })
    }

    /// PFC's `validate(state)` for the contacts `sel` (all: `None`) whose
    /// model asks for it (plugins exporting `validate_contact`), with each
    /// contact's geometry now; the model may update their rows. Runs at
    /// the start of each cycle command and after property changes. Free
    /// when no model in use asks for it.
    pub fn validate_contacts(&mut self, sel: Option<&[usize]>) -> Result<(), super::Error> {
        let reg = &self.models.registry;
        if !reg
            .names()
            .iter()
            .filter_map(|n| reg.find(n))
            .any(|id| reg.get(id).get().validates_contacts())
        {
            return Ok(());
        }
        let all: Vec<usize>;
        let sel = match sel {
            Some(s) => s,
            None => {
                all = (0..self.contacts.list.len()).collect();
                &all
            }
        };
        for &i in sel {
            let c = self.contacts.list[i];
            let m = self.models.registry.get(c.model as usize).clone();
            let m = m.get();
            if !m.validates_contacts() {
                continue;
            }
            let (e1, e2) = (c.e1 as usize, c.e2 as usize);
            let g = self.pair_geometry(c.kind, e1, e2, c.facet as usize);
            let b = &self.bodies.balls;
            let (r2, m_eff, kind) = match c.kind {
                ContactKind::BallBall => {
                    let (m1, m2) = (b.mass(e1), b.mass(e2));
                    (b.radius[e2], m1 * m2 / (m1 + m2), 0)
                }
                ContactKind::BallFacet => (0.0, b.mass(e1), 1),
            };
            let r1 = b.radius[e1];
            let row = self.contacts.row_mut(i);
            let inp = rpfc_plugin::FdIn {
                slots: row.as_mut_ptr(),
                contact_id: c.id,
                gap: g.gap,
                dt: self.clock.dt,
                r1,
                r2,
                m_eff,
                normal: [g.normal.x, g.normal.y],
                point: [g.point.x, g.point.y],
                kind,
                was_active: c.active as u32,
                ..Default::default()
            };
            m.validate_contacts(&[inp])
                .map_err(|message| super::Error::Contact {
                    id: c.id,
                    who: m.origin(),
                    message,
                })?;
        }
        Ok(())
    }

    /// Installs `slot`'s model on the contacts `sel` (`contact model`): state
    /// reset, properties from the slot with inheritance and methods.
    pub fn install_on_contacts(&mut self, sel: &[usize], slot: &CmatSlot) -> Result<(), String> {
        let slots = self.models.registry.get(slot.model).get().slots();
        self.contacts.ensure_stride(slots);
        let stride = self.contacts.stride;
        let mut rows = Vec::with_capacity(sel.len());
        for &c in sel {
            let ct = &self.contacts.list[c];
            let mut row = vec![0.0; stride];
            let gap = self.current_gap(ct);
            let inh = self.install(slot, ct.kind, ct.e1 as usize, ct.e2 as usize, gap, &mut row)?;
            rows.push((c, row, slot.model, inh));
        }
        self.write_installed(rows);
        Ok(())
    }

    /// Gives the contacts `sel` the model the CMAT gives a new contact
    /// (`contact cmat apply`; `null` where no slot applies).
    pub fn apply_cmat(&mut self, sel: &[usize]) -> Result<(), String> {
        let widest = self.setup.cmat.max_slots(&self.models.registry);
        self.contacts.ensure_stride(widest);
        let stride = self.contacts.stride.max(1);
        let mut rows = Vec::with_capacity(sel.len());
        for &c in sel {
            let ct = &self.contacts.list[c];
            let (kind, e1, e2) = (ct.kind, ct.e1 as usize, ct.e2 as usize);
            let mut row = vec![0.0; stride];
            let (model, inh) = match self.cmat_slot_for(kind, e1, e2, self.contact_point(ct)) {
                Some(slot) => {
                    let gap = self.current_gap(ct);
                    (slot.model, self.install(slot, kind, e1, e2, gap, &mut row)?)
                }
                None => (Registry::NULL, 0),
            };
            rows.push((c, row, model, inh));
        }
        self.write_installed(rows);
        Ok(())
    }

    /// Writes rows made by [`World::install`]: model, flags, inactive.
    fn write_installed(&mut self, rows: Vec<(usize, Vec<f64>, usize, u64)>) {
        let stride = self.contacts.stride;
        for (c, row, model, inh) in rows {
            self.contacts.row_mut(c).copy_from_slice(&row[..stride]);
            let ct = &mut self.contacts.list[c];
            ct.model = model as u16;
            ct.inherit = inh;
            ct.active = false;
        }
    }

    /// Runs model methods on the contacts `sel` (`contact method m1 … m2
    /// …`): for each contact, in contact order, methods `0..n` in turn;
    /// `resolve(k, model)` names method k for a contact's model (method
    /// index, argument values) or None when the model has no such method
    /// (the contact is skipped for it). The first error, of `resolve` or of
    /// a method (`method_error(k, message)`), is returned and nothing
    /// changes. Returns how many contacts a method ran on.
    pub fn run_contact_methods<E>(
        &mut self,
        sel: &[usize],
        n: usize,
        mut resolve: impl FnMut(
            usize,
            &dyn ContactModel,
        ) -> Result<Option<(usize, Vec<Option<f64>>)>, E>,
        method_error: impl Fn(usize, String) -> E,
    ) -> Result<usize, E> {
        let mut rows = Vec::with_capacity(sel.len());
        for &c in sel {
            let ct = &self.contacts.list[c];
            let m = self.models.registry.get(ct.model as usize).get();
            let geom = self.end_geometry(
                ct.kind,
                ct.e1 as usize,
                ct.e2 as usize,
                self.current_gap(ct),
            );
            let mut row = self.contacts.row(c).to_vec();
            let (mut set, mut ran) = (0u64, false);
            for k in 0..n {
                let Some((mi, vals)) = resolve(k, m)? else {
                    continue;
                };
                set |= m
                    .method(&mut row, mi, &vals, &geom)
                    .map_err(|e| method_error(k, e))?;
                ran = true;
            }
            if ran {
                rows.push((c, row, set));
            }
        }
        let changed = rows.len();
        for (c, row, set) in rows {
            let n = row.len();
            self.contacts.row_mut(c)[..n].copy_from_slice(&row);
            self.contacts.list[c].inherit &= !set;
        }
        Ok(changed)
    }
}
