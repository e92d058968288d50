# sources of traverse/src/vxm (owned by its area)
