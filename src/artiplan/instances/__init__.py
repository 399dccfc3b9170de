"""Planning instances: the frozen :class:`Instance` (and the 3D :class:`SpatialInstance`), their
JSON files, the generators and suites."""

from artiplan.instances.files import (
    DOMAIN_FILE,
    INSTANCE_FILE,
    PROBLEM_FILE,
    AnyInstance,
    load_instance,
    load_task,
    save_instance,
    task_texts,
    write_instance_files,
    write_suite,
)
from artiplan.instances.generator import (
    MEAN_DEG,
    SIGMA_DEG,
    cap_suite,
    generate_instance,
    instance_name,
    paper_suite,
    sample_configuration,
)
from artiplan.instances.instance import Instance
from artiplan.instances.jsonio import FORMAT, VERSION
from artiplan.instances.spatial import (
    SPATIAL_STEP,
    SpatialInstance,
    generate_spatial_instance,
    spatial_instance_name,
)

__all__ = [
    "DOMAIN_FILE",
    "FORMAT",
    "INSTANCE_FILE",
    "MEAN_DEG",
    "PROBLEM_FILE",
    "SIGMA_DEG",
    "SPATIAL_STEP",
    "VERSION",
    "AnyInstance",
    "Instance",
    "SpatialInstance",
    "cap_suite",
    "generate_instance",
    "generate_spatial_instance",
    "instance_name",
    "load_instance",
    "load_task",
    "paper_suite",
    "sample_configuration",
    "save_instance",
    "spatial_instance_name",
    "task_texts",
    "write_instance_files",
    "write_suite",
]
