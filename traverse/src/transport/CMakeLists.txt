# sources of traverse/src/transport (owned by its area)
