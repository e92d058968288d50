# sources of traverse/src/grbl (owned by its area)
