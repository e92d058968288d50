# sources of traverse/src/rig (owned by its area)
