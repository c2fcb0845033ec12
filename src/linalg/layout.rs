//! The chain structure of a track's DOFs (rail nodes in order along the track, sleepers as
//! leaves on them), as the local-flexibility solver and the contacts read it.

use crate::mesh::Mesh;

/// The chain structure of a track's DOFs: which DOFs make each chain node (in order along the
/// track) and each leaf, and the node each leaf hangs from.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLayout {
    /// DOFs per chain node, `b` (2 for one rail: deflection and rotation).
    pub block: usize,
    /// The DOFs of node `i` are `node_dofs[b i .. b (i + 1)]`.
    pub node_dofs: Vec<usize>,
    /// DOFs per leaf, `l` (1 for a sleeper that bounces).
    pub leaf_size: usize,
    /// The DOFs of leaf `s` are `leaf_dofs[l s .. l (s + 1)]`.
    pub leaf_dofs: Vec<usize>,
    /// The chain node each leaf couples to (with `leaf_on_element`, the first of two).
    pub leaf_node: Vec<usize>,
    /// True when each leaf couples to two neighbouring chain nodes, `leaf_node[s]` and
    /// `leaf_node[s] + 1` (a sleeper on a rail seat of a width: its seat element); false when
    /// it couples to `leaf_node[s]` alone (a point support).
    pub leaf_on_element: bool,
}

impl ChainLayout {
    /// The layout of a one-rail mesh: rail node `i` is chain node `i` (deflection, rotation),
    /// sleeper `s` a leaf of one DOF on the rail node above it (with rail seats of a width: on
    /// its seat element).
    pub fn of_mesh(mesh: &Mesh) -> Self {
        let nodes = mesh.node_count();
        ChainLayout {
            block: 2,
            node_dofs: (0..nodes)
                .flat_map(|i| [mesh.deflection_dof(i), mesh.rotation_dof(i)])
                .collect(),
            leaf_size: 1,
            leaf_dofs: (0..mesh.sleepers).map(|s| mesh.sleeper_dof(s)).collect(),
            leaf_node: (0..mesh.sleepers).map(|s| mesh.sleeper_node(s)).collect(),
            leaf_on_element: mesh.has_seats(),
        }
    }

    /// Number of chain nodes.
    pub fn node_count(&self) -> usize {
        self.node_dofs.len() / self.block
    }

    /// Number of chain nodes each leaf couples to: 1, or 2 on an element.
    pub fn leaf_span(&self) -> usize {
        1 + usize::from(self.leaf_on_element)
    }

    /// Number of leaves.
    pub fn leaf_count(&self) -> usize {
        self.leaf_node.len()
    }

    /// Total number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.node_dofs.len() + self.leaf_dofs.len()
    }
}
