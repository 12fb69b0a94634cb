//! Algebraic loops: a cycle of connections that closes through outputs depending directly on
//! inputs at the same communication point (direct feedthrough, as each FMU's
//! `ModelStructure/Outputs` dependencies say; an output without a `dependencies` attribute
//! depends on every input). Jacobi and Gauss-Seidel do not solve such a loop: they break it
//! with the previous point's values, which the warning says.

use std::collections::HashMap;

use fmi2::model_description::{Causality, ModelDescription};

use crate::system::{Connection, InstanceSpec, VariableRef};

/// One algebraic loop among `connections`, as the variables around it with the first one
/// repeated at the end (`a.y`, `b.u`, `b.y`, `a.u`, `a.y`), or `None`.
pub(super) fn find_loop(
    instances: &[InstanceSpec],
    connections: &[Connection],
) -> Option<Vec<String>> {
    let mut graph = Graph::default();
    for connection in connections {
        graph.edge(&connection.from, &connection.to);
    }
    // Through each instance: from a connected input to a connected output it feeds directly.
    for connection in connections {
        let output = &connection.from;
        let description = &instances[output.instance].fmu.description;
        for input in connections.iter().map(|c| &c.to) {
            if input.instance == output.instance && feeds_through(description, input, output) {
                graph.edge(input, output);
            }
        }
    }
    graph.cycle()
}

/// Whether `output` depends directly on `input`, both of the FMU `description` describes.
fn feeds_through(
    description: &ModelDescription,
    input: &VariableRef,
    output: &VariableRef,
) -> bool {
    let name = |v: &VariableRef| {
        v.path
            .split_once('.')
            .map_or(String::new(), |p| p.1.to_owned())
    };
    let (Some(input_index), Some(output_index)) = (
        description.index_of(&name(input)),
        description.index_of(&name(output)),
    ) else {
        return false;
    };
    let is_input = description
        .variable(&name(input))
        .is_some_and(|v| v.causality() == Causality::Input);
    let unknown = description
        .model_structure
        .outputs
        .as_ref()
        .and_then(|list| list.unknowns.iter().find(|u| u.index == output_index));
    match unknown.map(|u| u.dependencies.as_deref()) {
        // Not listed, or listed without dependencies: depends on every input.
        None | Some(None) => is_input,
        Some(Some(list)) => list
            .split_whitespace()
            .any(|index| index.parse() == Ok(input_index)),
    }
}

/// A directed graph over `instance.variable` paths.
#[derive(Default)]
struct Graph {
    /// Node names, by number.
    names: Vec<String>,
    /// Node numbers, by name.
    numbers: HashMap<String, usize>,
    /// Successors, by node number.
    next: Vec<Vec<usize>>,
}

impl Graph {
    /// The number of `variable`'s node, added if new.
    fn node(&mut self, variable: &VariableRef) -> usize {
        if let Some(&n) = self.numbers.get(&variable.path) {
            return n;
        }
        let n = self.names.len();
        self.names.push(variable.path.clone());
        self.numbers.insert(variable.path.clone(), n);
        self.next.push(Vec::new());
        n
    }

    /// Adds the edge `from` -> `to`.
    fn edge(&mut self, from: &VariableRef, to: &VariableRef) {
        let (a, b) = (self.node(from), self.node(to));
        if !self.next[a].contains(&b) {
            self.next[a].push(b);
        }
    }

    /// One cycle, by a depth-first search that keeps the path it is on.
    fn cycle(&self) -> Option<Vec<String>> {
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            New,
            OnPath,
            Done,
        }
        let mut marks = vec![Mark::New; self.names.len()];
        for root in 0..self.names.len() {
            if marks[root] != Mark::New {
                continue;
            }
            // The path, each node with the index of its next successor to visit.
            let mut path: Vec<(usize, usize)> = vec![(root, 0)];
            marks[root] = Mark::OnPath;
            while let Some(&mut (node, ref mut visited)) = path.last_mut() {
                let Some(&successor) = self.next[node].get(*visited) else {
                    marks[node] = Mark::Done;
                    path.pop();
                    continue;
                };
                *visited += 1;
                match marks[successor] {
                    Mark::OnPath => {
                        let start = path.iter().position(|&(n, _)| n == successor)?;
                        let mut names: Vec<String> = path[start..]
                            .iter()
                            .map(|&(n, _)| self.names[n].clone())
                            .collect();
                        names.push(self.names[successor].clone());
                        return Some(names);
                    }
                    Mark::New => {
                        marks[successor] = Mark::OnPath;
                        path.push((successor, 0));
                    }
                    Mark::Done => {}
                }
            }
        }
        None
    }
}
