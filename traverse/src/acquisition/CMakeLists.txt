# sources of traverse/src/acquisition (owned by its area)
