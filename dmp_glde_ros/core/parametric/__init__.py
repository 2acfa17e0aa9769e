"""Parametric DMPs (paper Section V-B): a GP from task parameters to forcing-term weights."""
from dmp_glde_ros.core.parametric.gaussian_process import (DEFAULT_LENGTH_SCALE,
                                                           DEFAULT_MAX_COVARIANCE,
                                                           GaussianProcess, as_task_parameters)
from dmp_glde_ros.core.parametric.parametric_dmp import (Endpoints, ForcingFit, KIND,
                                                         ParametricDmp, TrainedParametric,
                                                         central_task_parameter, dmp_for_model,
                                                         fit_parametric, from_model, to_model,
                                                         train_parametric_model)
from dmp_glde_ros.core.parametric.task_parameters import (RULE_HELP, resolve_task_parameters,
                                                          task_parameter_from_rule)

__all__ = ['DEFAULT_LENGTH_SCALE', 'DEFAULT_MAX_COVARIANCE', 'Endpoints', 'ForcingFit',
           'GaussianProcess', 'KIND', 'ParametricDmp', 'RULE_HELP', 'TrainedParametric',
           'as_task_parameters', 'central_task_parameter', 'dmp_for_model', 'fit_parametric',
           'from_model', 'resolve_task_parameters', 'task_parameter_from_rule', 'to_model',
           'train_parametric_model']
