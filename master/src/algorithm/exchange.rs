//! Moving values along connections: each instance's connected outputs are read into one
//! buffer per type, and each instance's connected inputs are written from those buffers,
//! one `fmi2Get*`/`fmi2Set*` call per type and instance. Buffers are allocated once; the
//! per-step path allocates nothing (except for String connections).

use fmi2::model_description::BaseType;

use crate::import::{FmuError, Instance};
use crate::system::System;

/// Where an input's value comes from: a slot in a source instance's output buffer.
#[derive(Clone, Copy, Debug)]
struct Source {
    instance: usize,
    slot: usize,
    gain: f64,
    offset: f64,
}

/// The values of one base type an instance reads (outputs) or writes (inputs).
#[derive(Default, Debug)]
struct Lane<T> {
    vrs: Vec<u32>,
    values: Vec<T>,
    sources: Vec<Source>,
}

impl<T: Clone + Default> Lane<T> {
    fn push(&mut self, vr: u32, source: Option<Source>) -> usize {
        if let Some(slot) = self.vrs.iter().position(|v| *v == vr) {
            return slot;
        }
        self.vrs.push(vr);
        self.values.push(T::default());
        if let Some(source) = source {
            self.sources.push(source);
        }
        self.vrs.len() - 1
    }
}

/// The connected outputs and inputs of one instance.
#[derive(Default, Debug)]
struct Ports {
    real_out: Lane<f64>,
    integer_out: Lane<i32>,
    boolean_out: Lane<i32>,
    string_out: Vec<(u32, String)>,
    real_in: Lane<f64>,
    integer_in: Lane<i32>,
    boolean_in: Lane<i32>,
    string_in: Lane<String>,
}

/// The data flow of a system.
#[derive(Debug)]
pub struct Exchange {
    ports: Vec<Ports>,
}

impl Exchange {
    /// Plans the exchange for `system`'s connections.
    pub fn new(system: &System) -> Self {
        let mut ports: Vec<Ports> = (0..system.instances.len())
            .map(|_| Ports::default())
            .collect();
        for connection in &system.connections {
            let (from, to) = (&connection.from, &connection.to);
            let source = |slot| Source {
                instance: from.instance,
                slot,
                gain: connection.gain,
                offset: connection.offset,
            };
            let out = &mut ports[from.instance];
            let slot = match from.kind {
                BaseType::Real => out.real_out.push(from.value_reference, None),
                BaseType::Integer | BaseType::Enumeration => {
                    out.integer_out.push(from.value_reference, None)
                }
                BaseType::Boolean => out.boolean_out.push(from.value_reference, None),
                BaseType::String => match out
                    .string_out
                    .iter()
                    .position(|(v, _)| *v == from.value_reference)
                {
                    Some(slot) => slot,
                    None => {
                        out.string_out.push((from.value_reference, String::new()));
                        out.string_out.len() - 1
                    }
                },
            };
            let input = &mut ports[to.instance];
            match to.kind {
                BaseType::Real => input.real_in.push(to.value_reference, Some(source(slot))),
                BaseType::Integer | BaseType::Enumeration => input
                    .integer_in
                    .push(to.value_reference, Some(source(slot))),
                BaseType::Boolean => input
                    .boolean_in
                    .push(to.value_reference, Some(source(slot))),
                BaseType::String => input.string_in.push(to.value_reference, Some(source(slot))),
            };
        }
        Self { ports }
    }

    /// Reads instance `index`'s connected outputs.
    pub fn read_outputs(&mut self, index: usize, instance: &Instance) -> Result<(), FmuError> {
        let ports = &mut self.ports[index];
        if !ports.real_out.vrs.is_empty() {
            instance.get_real(&ports.real_out.vrs, &mut ports.real_out.values)?;
        }
        if !ports.integer_out.vrs.is_empty() {
            instance.get_integer(&ports.integer_out.vrs, &mut ports.integer_out.values)?;
        }
        if !ports.boolean_out.vrs.is_empty() {
            instance.get_boolean(&ports.boolean_out.vrs, &mut ports.boolean_out.values)?;
        }
        if !ports.string_out.is_empty() {
            let vrs: Vec<u32> = ports.string_out.iter().map(|(v, _)| *v).collect();
            for (slot, value) in ports.string_out.iter_mut().zip(instance.get_string(&vrs)?) {
                slot.1 = value;
            }
        }
        Ok(())
    }

    /// The value references of instance `index`'s connected Real inputs, in the order
    /// [`Exchange::coupled_reals`] and [`Exchange::write_inputs_with`] use.
    pub fn real_inputs(&self, index: usize) -> &[u32] {
        &self.ports[index].real_in.vrs
    }

    /// The instance that feeds each of instance `index`'s connected Real inputs.
    pub fn real_input_sources(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        self.ports[index].real_in.sources.iter().map(|s| s.instance)
    }

    /// Instance `index`'s connected Real inputs as the outputs read last give them
    /// (`gain * output + offset`), into `values`.
    pub fn coupled_reals(&self, index: usize, values: &mut [f64]) {
        self.coupled_reals_by(index, values, |_, _, raw| raw);
    }

    /// As [`Exchange::coupled_reals`], with each output first passed through
    /// `output(source instance, slot in its Real outputs, value read last)`.
    pub fn coupled_reals_by(
        &self,
        index: usize,
        values: &mut [f64],
        output: impl Fn(usize, usize, f64) -> f64,
    ) {
        let lane = &self.ports[index].real_in;
        for (value, source) in values.iter_mut().zip(&lane.sources) {
            let raw = self.ports[source.instance].real_out.values[source.slot];
            *value = source.gain * output(source.instance, source.slot, raw) + source.offset;
        }
    }

    /// Instance `index`'s connected Real outputs as read last.
    pub fn real_outputs(&self, index: usize) -> &[f64] {
        &self.ports[index].real_out.values
    }

    /// Writes instance `index`'s connected inputs from the outputs read last.
    pub fn write_inputs(&mut self, index: usize, instance: &mut Instance) -> Result<(), FmuError> {
        let mut reals = std::mem::take(&mut self.ports[index].real_in.values);
        self.coupled_reals(index, &mut reals);
        self.ports[index].real_in.values = reals;
        self.write_lanes(index, instance)
    }

    /// Writes instance `index`'s connected inputs: the Reals from `reals` (in the order of
    /// [`Exchange::real_inputs`]), the others from the outputs read last.
    pub fn write_inputs_with(
        &mut self,
        index: usize,
        instance: &mut Instance,
        reals: &[f64],
    ) -> Result<(), FmuError> {
        self.ports[index].real_in.values.copy_from_slice(reals);
        self.write_lanes(index, instance)
    }

    /// Sets instance `index`'s Real inputs to their lane's values, and its other inputs
    /// from the outputs read last.
    fn write_lanes(&mut self, index: usize, instance: &mut Instance) -> Result<(), FmuError> {
        let (before, rest) = self.ports.split_at_mut(index);
        let (this, after) = rest.split_first_mut().expect("index in range");
        let source_ports = |i: usize| -> &Ports {
            match i.cmp(&index) {
                std::cmp::Ordering::Less => &before[i],
                std::cmp::Ordering::Greater => &after[i - index - 1],
                std::cmp::Ordering::Equal => {
                    unreachable!("an instance is its own source only through `this`")
                }
            }
        };
        let real = &this.real_in;
        if !real.vrs.is_empty() {
            instance.set_real(&real.vrs, &real.values)?;
        }
        // An instance may feed itself; read those values from `this` first.
        let integer = &mut this.integer_in;
        for (value, source) in integer.values.iter_mut().zip(&integer.sources) {
            *value = if source.instance == index {
                this.integer_out.values[source.slot]
            } else {
                source_ports(source.instance).integer_out.values[source.slot]
            };
        }
        if !integer.vrs.is_empty() {
            instance.set_integer(&integer.vrs, &integer.values)?;
        }
        let boolean = &mut this.boolean_in;
        for (value, source) in boolean.values.iter_mut().zip(&boolean.sources) {
            *value = if source.instance == index {
                this.boolean_out.values[source.slot]
            } else {
                source_ports(source.instance).boolean_out.values[source.slot]
            };
        }
        if !boolean.vrs.is_empty() {
            instance.set_boolean(&boolean.vrs, &boolean.values)?;
        }
        let string = &mut this.string_in;
        for (value, source) in string.values.iter_mut().zip(&string.sources) {
            value.clone_from(if source.instance == index {
                &this.string_out[source.slot].1
            } else {
                &source_ports(source.instance).string_out[source.slot].1
            });
        }
        if !string.vrs.is_empty() {
            instance.set_string(&string.vrs, &string.values)?;
        }
        Ok(())
    }
}
