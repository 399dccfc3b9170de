"""Pictures of the robot loop: objects and configurations, the execution animation, and
the robustness plot (matplotlib with the Agg backend, pillow for GIFs)."""
