# One planned manipulation: a ground PDDL action and what it means physically.
uint8 SIDE_DOWNSTREAM = 0   # the links after the joint turn, the upstream side is held
uint8 SIDE_UPSTREAM = 1     # the links before the joint turn, the downstream side is held

uint32 index                # position in the plan, from 0
uint32 dispatch_id          # unique per dispatch in a task (0 in a plan not yet dispatched)
string action               # the PDDL action's name
string[] arguments          # its ground arguments
uint32 joint                # the joint turned about, j1 = 1
float64 rotation_deg        # the physical rotation of the turned side, signed degrees
uint8 side                  # SIDE_*: which side of the joint turns
uint32 turned_link          # the link the turning gripper grasps
uint32 held_link            # the link kept still (0: the table keeps it still)
