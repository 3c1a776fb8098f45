# Unit-cell FE database (Fig. 2a): mesh -> cell solve per grid point -> table.
