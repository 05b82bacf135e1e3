# (targets of this folder)
