# Copyright 2026 dmp_glde_ros developers
# All rights reserved.
#
# Permission is hereby granted, free of charge, to any person obtaining a copy
# of this software and associated documentation files (the "Software"), to deal
# in the Software without restriction, including without limitation the rights
# to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
# copies of the Software, and to permit persons to whom the Software is
# furnished to do so, subject to the following conditions:
#
# The above copyright notice and this permission notice shall be included in
# all copies or substantial portions of the Software.
#
# THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
# IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
# FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL
# THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
# LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
# OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN
# THE SOFTWARE.

"""
``tf2_msgs/TFMessage`` -> poses of a child frame in a parent frame, composing chains.

tf2_ros is not available from PyPI, and a bag reader needs only the part of it that keeps the
latest transform of every edge and composes a chain; that is `TransformTree`.
`TfChainSampler` turns a stream of ``/tf`` and ``/tf_static`` messages into samples of one
frame pair, emitting one sample whenever a dynamic edge on the chain changes.
"""
from __future__ import annotations

from typing import Any, Dict, List, Optional, Set, Tuple

from msg_adapters.pose import compose, invert, pose_to_arrays
from msg_adapters.stamps import stamp_to_ns
import numpy as np


def _strip(frame: str) -> str:
    # tf2 ignores a leading slash (a ROS 1 habit that still shows up in bags).
    return str(frame).lstrip('/')


class TransformTree:
    """Latest transform of every parent -> child edge seen so far (a tree, as in tf2)."""

    def __init__(self) -> None:
        # child -> (parent, position (3,), quaternion (4,), stamp ns, is_static)
        self._edges: Dict[str, Tuple[str, np.ndarray, np.ndarray, int, bool]] = {}
        self._version = 0

    @property
    def frames(self) -> Set[str]:
        """Every frame named as parent or child."""
        out = set(self._edges)
        out.update(e[0] for e in self._edges.values())
        return out

    @property
    def version(self) -> int:
        """Incremented whenever the tree's topology changes (new edge or new parent)."""
        return self._version

    def update(self, msg: Any, static: bool = False) -> List[str]:
        """Store the transforms of a TFMessage-like ``msg``; return the updated children."""
        updated = []
        for tr in msg.transforms:
            parent = _strip(tr.header.frame_id)
            child = _strip(tr.child_frame_id)
            p, q = pose_to_arrays(tr.transform)
            old = self._edges.get(child)
            if old is None or old[0] != parent:
                self._version += 1
            self._edges[child] = (parent, p, q, stamp_to_ns(tr.header.stamp), static)
            updated.append(child)
        return updated

    def _ancestors(self, frame: str) -> List[str]:
        chain = [frame]
        while chain[-1] in self._edges:
            parent = self._edges[chain[-1]][0]
            if parent in chain:
                raise ValueError(f'TF has a cycle through frame {parent!r}')
            chain.append(parent)
        return chain

    def chain(self, parent: str, child: str) -> Optional[Tuple[List[str], List[str]]]:
        """
        Return the edges from the common ancestor down to ``child`` and to ``parent``.

        Edges are child frame names; ``None`` when the two frames are not connected.
        """
        parent, child = _strip(parent), _strip(child)
        up_child = self._ancestors(child)
        up_parent = self._ancestors(parent)
        in_parent = set(up_parent)
        common = next((f for f in up_child if f in in_parent), None)
        if common is None:
            return None
        return (up_child[:up_child.index(common)], up_parent[:up_parent.index(common)])

    def _pose_from(self, edges: List[str]) -> Tuple[np.ndarray, np.ndarray]:
        p = np.zeros(3)
        q = np.array([0.0, 0.0, 0.0, 1.0])
        for child in reversed(edges):
            _, pe, qe, _, _ = self._edges[child]
            p, q = compose(p, q, pe, qe)
        return p, q

    def lookup(self, parent: str, child: str) -> Tuple[np.ndarray, np.ndarray]:
        """
        Latest pose of ``child`` in ``parent``: position (3,) m, quaternion (4,) x y z w.

        Raises
        ------
        ValueError
            If either frame is unknown or the two are not connected.

        """
        edges = self.chain(parent, child)
        if edges is None:
            raise ValueError(self.describe_missing(parent, child))
        return self._lookup_edges(edges)

    def _lookup_edges(self, edges: Tuple[List[str], List[str]]
                      ) -> Tuple[np.ndarray, np.ndarray]:
        to_child, to_parent = edges
        p_c, q_c = self._pose_from(to_child)
        p_p, q_p = self._pose_from(to_parent)
        p_inv, q_inv = invert(p_p, q_p)
        return compose(p_inv, q_inv, p_c, q_c)

    def edge_info(self, child: str) -> Tuple[int, bool]:
        """(stamp ns, is_static) of the edge ending in ``child``."""
        _, _, _, stamp, static = self._edges[child]
        return stamp, static

    def describe_missing(self, parent: str, child: str) -> str:
        """One sentence saying why ``parent`` -> ``child`` cannot be looked up."""
        frames = sorted(self.frames)
        for name in (_strip(parent), _strip(child)):
            if name not in self.frames:
                return f'frame {name!r} is not in the TF data; frames present: {frames}'
        return f'frames {parent!r} and {child!r} are not connected in the TF tree'


class TfChainSampler:
    """
    Samples of the pose of ``child`` in ``parent`` from a stream of TF messages.

    Feed ``/tf`` messages with ``static=False`` and ``/tf_static`` with ``static=True``, in
    bag order. Each call that changes a dynamic edge of the chain yields one sample, stamped
    with the newest stamp among the chain's dynamic edges.
    """

    def __init__(self, parent: str, child: str) -> None:
        if not str(parent).strip() or not str(child).strip():
            raise ValueError(f'parent and child frame must be non-empty, got {parent!r}, '
                             f'{child!r}')
        self.parent = _strip(parent)
        self.child = _strip(child)
        self.tree = TransformTree()
        self._chain: Optional[Tuple[List[str], List[str]]] = None
        self._chain_version = -1

    def feed(self, msg: Any, static: bool = False
             ) -> Optional[Tuple[int, np.ndarray, np.ndarray]]:
        """Add a TFMessage-like ``msg``; return ``(stamp_ns, position, quaternion)`` or None."""
        updated = self.tree.update(msg, static)
        if self._chain_version != self.tree.version:
            self._chain = self.tree.chain(self.parent, self.child)
            self._chain_version = self.tree.version
        if self._chain is None:
            return None
        edges = self._chain[0] + self._chain[1]
        if static or not any(e in edges for e in updated):
            return None
        stamps = [s for s, is_static in map(self.tree.edge_info, edges) if not is_static]
        p, q = self.tree._lookup_edges(self._chain)
        return max(stamps), p, q
